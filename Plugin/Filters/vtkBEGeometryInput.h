// VTK -> beGeometry helpers shared by the hull, distance and intersection filters: fibers (line
// and polyline cells of any point set) and triangle surfaces as be:: views, borrowing VTK's
// buffers where their types allow and copying otherwise. Not wrapped.
#ifndef vtkBEGeometryInput_h
#define vtkBEGeometryInput_h

#include "be/GeometryTypes.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataObject;
class vtkPointSet;
class vtkPolyData;

namespace vtkBEGeometryInput
{
struct Fibers
{
  be::FiberView view;
  std::vector<float> points; ///< used when the input's points are not float
  std::vector<int64_t> offsets, indices;
  std::vector<int64_t> cellIds; ///< input cell id of each fiber
  std::vector<int32_t> labels;  ///< per fiber, when a label array was found
  bool hasLabels = false;
};

/// The line and polyline cells of a vtkPolyData or vtkUnstructuredGrid (other cells are
/// ignored). labelArray (may be null or empty): a numeric cell array whose rounded values group
/// fibers into bundles; a missing array is not an error (hasLabels stays false). False with
/// why set when there are no points or no line cells.
bool GetFibers(vtkPointSet* input, const char* labelArray, Fibers& out, std::string& why);

/// Points of any point set as float xyz (borrowed when already float).
struct Points
{
  const float* xyz = nullptr;
  size_t count = 0;
  std::vector<float> copy;
};
void GetPoints(vtkPointSet* input, Points& out);

struct Surface
{
  be::MeshView view;
  std::vector<float> points;
  std::vector<int64_t> triangles;
};

/// The polygons and triangle strips of a polydata as triangles (polygons fanned). False with
/// why set when there are none.
bool GetSurface(vtkPolyData* input, Surface& out, std::string& why);

/// A progress callback reporting into alg's progress (mapped onto [lo, hi]) and returning
/// false once the user aborts.
be::ProgressCallback Progress(vtkAlgorithm* alg, double lo = 0.0, double hi = 1.0);
}

#endif
