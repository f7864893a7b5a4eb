// Image <-> be:: helpers shared by the filters: the voxel grid of a vtkImageData and its point
// arrays as plain typed buffers. Not wrapped.
#ifndef vtkBEImageArrays_h
#define vtkBEImageArrays_h

#include "be/Tracking.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkImageData;

namespace vtkBEImageArrays
{
/// The grid of img (its own extent: voxel 0 is the first point of the extent).
be::VoxelGrid Grid(vtkImageData* img);

/// Copies the named point array into out as float (components checked); false when absent
/// or when the component count differs (why says which).
bool FloatArray(vtkImageData* img, const char* name, int components, std::vector<float>& out, std::string& why);
/// Same for uint8 (values rounded and clamped to 0..255).
bool ByteArray(vtkImageData* img, const char* name, std::vector<uint8_t>& out, std::string& why);
/// Nonzero test of the first component of the active scalars (or the first point array).
bool NonzeroMask(vtkImageData* img, std::vector<uint8_t>& out, std::string& why);
}

#endif
