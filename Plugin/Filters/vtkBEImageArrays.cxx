#include "vtkBEImageArrays.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkPointData.h"

#include <algorithm>
#include <cmath>

namespace vtkBEImageArrays
{
//------------------------------------------------------------------------------
be::VoxelGrid Grid(vtkImageData* img)
{
  be::VoxelGrid g;
  int ext[6];
  img->GetExtent(ext);
  double o[3], s[3];
  img->GetOrigin(o);
  img->GetSpacing(s);
  const double* d = img->GetDirectionMatrix()->GetData();
  for (int a = 0; a < 3; ++a)
  {
    g.dims[a] = ext[2 * a + 1] - ext[2 * a] + 1;
    g.spacing[a] = s[a];
  }
  for (int i = 0; i < 9; ++i)
  {
    g.direction[i] = d[i];
  }
  // VTK places absolute index (i,j,k) at origin + D*(spacing*ijk); grid index 0 is the
  // extent's first point.
  for (int r = 0; r < 3; ++r)
  {
    g.origin[r] = o[r];
    for (int c = 0; c < 3; ++c)
    {
      g.origin[r] += d[3 * r + c] * s[c] * ext[2 * c];
    }
  }
  return g;
}

//------------------------------------------------------------------------------
bool FloatArray(vtkImageData* img, const char* name, int components, std::vector<float>& out, std::string& why)
{
  vtkDataArray* a = img->GetPointData()->GetArray(name);
  if (!a)
  {
    why = std::string("no point array '") + name + "'";
    return false;
  }
  if (a->GetNumberOfComponents() != components)
  {
    why = std::string("point array '") + name + "' has " + std::to_string(a->GetNumberOfComponents()) +
      " components, expected " + std::to_string(components);
    return false;
  }
  const vtkIdType n = a->GetNumberOfTuples() * components;
  out.resize(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    out[i] = static_cast<float>(a->GetComponent(i / components, static_cast<int>(i % components)));
  }
  return true;
}

//------------------------------------------------------------------------------
bool ByteArray(vtkImageData* img, const char* name, std::vector<uint8_t>& out, std::string& why)
{
  vtkDataArray* a = img->GetPointData()->GetArray(name);
  if (!a)
  {
    why = std::string("no point array '") + name + "'";
    return false;
  }
  const vtkIdType n = a->GetNumberOfTuples();
  out.resize(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = a->GetComponent(i, 0);
    out[i] = std::isfinite(v) ? static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)) : 0;
  }
  return true;
}

//------------------------------------------------------------------------------
bool NonzeroMask(vtkImageData* img, std::vector<uint8_t>& out, std::string& why)
{
  vtkDataArray* a = img->GetPointData()->GetScalars();
  if (!a && img->GetPointData()->GetNumberOfArrays() > 0)
  {
    a = img->GetPointData()->GetArray(0);
  }
  if (!a)
  {
    why = "the mask image has no point array";
    return false;
  }
  const vtkIdType n = a->GetNumberOfTuples();
  out.resize(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = a->GetComponent(i, 0);
    out[i] = (std::isfinite(v) && v != 0) ? 1 : 0;
  }
  return true;
}
}
