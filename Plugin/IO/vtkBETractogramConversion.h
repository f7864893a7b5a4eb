// Conversion between be::Tractogram (VTK-free) and vtkPolyData polylines. Not wrapped.
#ifndef vtkBETractogramConversion_h
#define vtkBETractogramConversion_h

#include "be/Tractogram.h"

#include <cstddef>

class vtkPolyData;

namespace vtkBETractogramConversion
{
/// Moves streamlines [first, last) of t into pd (points, polylines, point/cell arrays, and the
/// volume reference as field data "VoxelToRAS", "ReferenceDimensions", "ReferenceVoxelSize").
/// t's point buffer is released as early as possible to keep the peak memory low.
void ToPolyData(be::Tractogram& t, size_t first, size_t last, vtkPolyData* pd);

/// Polylines (and lines) of pd with their numeric point/cell arrays and reference field data.
be::Tractogram FromPolyData(vtkPolyData* pd);
}

#endif
