#include "vtkBETractogramConversion.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTypeInt32Array.h"
#include "vtkTypeInt64Array.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>

namespace vtkBETractogramConversion
{
namespace
{
template <typename IdArray>
void BuildLines(const std::vector<int64_t>& offsets, size_t first, size_t last, vtkCellArray* cells)
{
  using T = typename IdArray::ValueType;
  const int64_t base = offsets[first];
  vtkNew<IdArray> off;
  off->SetNumberOfValues(static_cast<vtkIdType>(last - first + 1));
  for (size_t s = first; s <= last; ++s)
  {
    off->SetValue(static_cast<vtkIdType>(s - first), static_cast<T>(offsets[s] - base));
  }
  vtkNew<IdArray> conn;
  const int64_t n = offsets[last] - base;
  conn->SetNumberOfValues(static_cast<vtkIdType>(n));
  T* c = conn->GetPointer(0);
  std::iota(c, c + n, T(0));
  cells->SetData(off, conn);
}

// Hands a std::vector's buffer to a vtkFloatArray without copying: VTK's free callback gets only
// the data pointer, so the vectors are parked here until VTK releases them. The map and its
// mutex are never destroyed: arrays still alive at exit (pvpython's sys.exit leaves pipeline
// outputs to be deleted after static destructors ran) would otherwise free into a destroyed
// map ("double free or corruption", then a hang until the test timed out).
std::mutex& AdoptedMutex()
{
  static std::mutex* m = new std::mutex;
  return *m;
}
std::map<void*, std::vector<float>>& Adopted()
{
  static auto* adopted = new std::map<void*, std::vector<float>>;
  return *adopted;
}

void ReleaseAdopted(void* p)
{
  std::lock_guard<std::mutex> lock(AdoptedMutex());
  Adopted().erase(p);
}

vtkSmartPointer<vtkFloatArray> AdoptVector(std::vector<float>&& v, int components)
{
  auto arr = vtkSmartPointer<vtkFloatArray>::New();
  arr->SetNumberOfComponents(components);
  if (v.empty())
  {
    return arr;
  }
  float* data = v.data();
  const vtkIdType n = static_cast<vtkIdType>(v.size());
  {
    std::lock_guard<std::mutex> lock(AdoptedMutex());
    Adopted().emplace(data, std::move(v));
  }
  arr->SetArray(data, n, 0, vtkFloatArray::VTK_DATA_ARRAY_USER_DEFINED);
  arr->SetArrayFreeFunction(&ReleaseAdopted);
  return arr;
}

vtkSmartPointer<vtkFloatArray> Slice(const be::NamedArray& a, size_t first, size_t last)
{
  auto arr = vtkSmartPointer<vtkFloatArray>::New();
  arr->SetName(a.name.c_str());
  arr->SetNumberOfComponents(a.components);
  arr->SetNumberOfTuples(static_cast<vtkIdType>(last - first));
  std::memcpy(arr->GetPointer(0), a.values.data() + first * a.components,
    (last - first) * a.components * sizeof(float));
  return arr;
}

be::NamedArray ToNamed(vtkDataArray* a, const std::vector<vtkIdType>& ids)
{
  be::NamedArray out;
  out.name = a->GetName() ? a->GetName() : "";
  out.components = a->GetNumberOfComponents();
  out.values.reserve(ids.size() * out.components);
  for (vtkIdType id : ids)
  {
    for (int c = 0; c < out.components; ++c)
    {
      out.values.push_back(static_cast<float>(a->GetComponent(id, c)));
    }
  }
  return out;
}
}

//------------------------------------------------------------------------------
void ToPolyData(be::Tractogram& t, size_t first, size_t last, vtkPolyData* pd)
{
  last = std::min(last, t.numStreamlines());
  first = std::min(first, last);
  const size_t p0 = static_cast<size_t>(t.offsets[first]);
  const size_t p1 = static_cast<size_t>(t.offsets[last]);

  vtkSmartPointer<vtkFloatArray> coords;
  if (p0 == 0 && p1 == t.numPoints())
  {
    coords = AdoptVector(std::move(t.points), 3); // the whole file: no copy of the points
  }
  else
  {
    coords = vtkSmartPointer<vtkFloatArray>::New();
    coords->SetNumberOfComponents(3);
    coords->SetNumberOfTuples(static_cast<vtkIdType>(p1 - p0));
    std::memcpy(coords->GetPointer(0), t.points.data() + 3 * p0, (p1 - p0) * 3 * sizeof(float));
  }
  std::vector<float>().swap(t.points);
  vtkNew<vtkPoints> points;
  points->SetData(coords);
  pd->SetPoints(points);

  vtkNew<vtkCellArray> lines;
  if (p1 - p0 < static_cast<size_t>(std::numeric_limits<int32_t>::max()))
  {
    BuildLines<vtkTypeInt32Array>(t.offsets, first, last, lines);
  }
  else
  {
    BuildLines<vtkTypeInt64Array>(t.offsets, first, last, lines);
  }
  pd->SetLines(lines);

  for (const auto& a : t.pointData)
  {
    pd->GetPointData()->AddArray(Slice(a, p0, p1));
  }
  for (const auto& a : t.cellData)
  {
    pd->GetCellData()->AddArray(Slice(a, first, last));
  }
  if (t.reference.valid)
  {
    vtkNew<vtkDoubleArray> m;
    m->SetName("VoxelToRAS");
    m->SetNumberOfTuples(16);
    for (int i = 0; i < 16; ++i)
    {
      m->SetValue(i, t.reference.voxelToRAS[i]);
    }
    vtkNew<vtkIntArray> dims;
    dims->SetName("ReferenceDimensions");
    dims->SetNumberOfTuples(3);
    vtkNew<vtkDoubleArray> vs;
    vs->SetName("ReferenceVoxelSize");
    vs->SetNumberOfTuples(3);
    for (int i = 0; i < 3; ++i)
    {
      dims->SetValue(i, t.reference.dimensions[i]);
      vs->SetValue(i, t.reference.voxelSize[i]);
    }
    pd->GetFieldData()->AddArray(m);
    pd->GetFieldData()->AddArray(dims);
    pd->GetFieldData()->AddArray(vs);
  }
}

//------------------------------------------------------------------------------
be::Tractogram FromPolyData(vtkPolyData* pd)
{
  be::Tractogram t;
  vtkCellArray* lines = pd->GetLines();
  vtkPoints* pts = pd->GetPoints();
  std::vector<vtkIdType> pointIds, cellIds;
  if (lines && pts)
  {
    const vtkIdType firstLineCell = pd->GetNumberOfVerts();
    vtkIdType npts;
    const vtkIdType* ids;
    vtkIdType cell = 0;
    double x[3];
    for (lines->InitTraversal(); lines->GetNextCell(npts, ids); ++cell)
    {
      if (npts < 1)
      {
        continue;
      }
      for (vtkIdType i = 0; i < npts; ++i)
      {
        pts->GetPoint(ids[i], x);
        t.points.push_back(static_cast<float>(x[0]));
        t.points.push_back(static_cast<float>(x[1]));
        t.points.push_back(static_cast<float>(x[2]));
        pointIds.push_back(ids[i]);
      }
      t.offsets.push_back(static_cast<int64_t>(t.points.size() / 3));
      cellIds.push_back(firstLineCell + cell);
    }
  }
  auto collect = [](vtkFieldData* fd, const std::vector<vtkIdType>& ids, std::vector<be::NamedArray>& out) {
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* a = vtkDataArray::SafeDownCast(fd->GetAbstractArray(i));
      if (a && a->GetName() && *a->GetName())
      {
        out.push_back(ToNamed(a, ids));
      }
    }
  };
  collect(pd->GetPointData(), pointIds, t.pointData);
  collect(pd->GetCellData(), cellIds, t.cellData);

  vtkFieldData* fd = pd->GetFieldData();
  vtkDataArray* m = fd ? fd->GetArray("VoxelToRAS") : nullptr;
  vtkDataArray* dims = fd ? fd->GetArray("ReferenceDimensions") : nullptr;
  vtkDataArray* vs = fd ? fd->GetArray("ReferenceVoxelSize") : nullptr;
  if (m && m->GetNumberOfValues() == 16 && dims && dims->GetNumberOfValues() == 3 && vs &&
    vs->GetNumberOfValues() == 3)
  {
    for (int i = 0; i < 16; ++i)
    {
      t.reference.voxelToRAS[i] = m->GetComponent(i, 0);
    }
    for (int i = 0; i < 3; ++i)
    {
      t.reference.dimensions[i] = static_cast<int>(dims->GetComponent(i, 0));
      t.reference.voxelSize[i] = static_cast<float>(vs->GetComponent(i, 0));
    }
    t.reference.valid = true;
  }
  return t;
}
}
