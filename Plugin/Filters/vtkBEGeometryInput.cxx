#include "vtkBEGeometryInput.h"

#include "vtkAlgorithm.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnstructuredGrid.h"

#include <cmath>
#include <type_traits>

namespace vtkBEGeometryInput
{
//------------------------------------------------------------------------------
void GetPoints(vtkPointSet* input, Points& out)
{
  out = Points();
  vtkPoints* pts = input ? input->GetPoints() : nullptr;
  if (!pts || pts->GetNumberOfPoints() == 0)
  {
    return;
  }
  out.count = static_cast<size_t>(pts->GetNumberOfPoints());
  if (auto* f = vtkFloatArray::SafeDownCast(pts->GetData()))
  {
    out.xyz = f->GetPointer(0);
    return;
  }
  out.copy.resize(3 * out.count);
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i)
  {
    double p[3];
    pts->GetPoint(i, p);
    for (int k = 0; k < 3; ++k)
    {
      out.copy[3 * static_cast<size_t>(i) + k] = static_cast<float>(p[k]);
    }
  }
  out.xyz = out.copy.data();
}

namespace
{

void CopyArray(vtkDataArray* a, std::vector<int64_t>& out)
{
  const vtkIdType n = a->GetNumberOfTuples();
  out.resize(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    out[static_cast<size_t>(i)] = static_cast<int64_t>(a->GetTuple1(i));
  }
}
}

//------------------------------------------------------------------------------
bool GetFibers(vtkPointSet* input, const char* labelArray, Fibers& out, std::string& why)
{
  out = Fibers();
  if (!input || !input->GetPoints() || input->GetNumberOfPoints() == 0)
  {
    why = "the input has no points";
    return false;
  }
  Points pts;
  GetPoints(input, pts);
  if (!pts.copy.empty())
  {
    out.points = std::move(pts.copy);
    pts.xyz = out.points.data();
  }
  out.view.points = pts.xyz;
  out.view.numPoints = pts.count;

  if (auto* pd = vtkPolyData::SafeDownCast(input))
  {
    vtkCellArray* lines = pd->GetLines();
    const vtkIdType nl = lines ? lines->GetNumberOfCells() : 0;
    if (nl == 0)
    {
      why = "the input has no line or polyline cells (fibers)";
      return false;
    }
    if (lines->IsStorage64Bit())
    {
      // Borrowed: the input outlives the computation.
      out.view.offsets = reinterpret_cast<const int64_t*>(lines->GetOffsetsArray64()->GetPointer(0));
      out.view.indices = reinterpret_cast<const int64_t*>(lines->GetConnectivityArray64()->GetPointer(0));
    }
    else
    {
      CopyArray(lines->GetOffsetsArray(), out.offsets);
      CopyArray(lines->GetConnectivityArray(), out.indices);
      out.view.offsets = out.offsets.data();
      out.view.indices = out.indices.data();
    }
    out.view.numFibers = static_cast<size_t>(nl);
    // Cell data of a polydata runs verts, lines, polys, strips.
    const vtkIdType first = pd->GetNumberOfVerts();
    out.cellIds.resize(static_cast<size_t>(nl));
    for (vtkIdType i = 0; i < nl; ++i)
    {
      out.cellIds[static_cast<size_t>(i)] = first + i;
    }
  }
  else if (auto* ug = vtkUnstructuredGrid::SafeDownCast(input))
  {
    out.offsets.push_back(0);
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c)
    {
      const int type = ug->GetCellType(c);
      if (type != VTK_LINE && type != VTK_POLY_LINE)
      {
        continue;
      }
      ug->GetCellPoints(c, ids);
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      {
        out.indices.push_back(static_cast<int64_t>(ids->GetId(k)));
      }
      out.offsets.push_back(static_cast<int64_t>(out.indices.size()));
      out.cellIds.push_back(c);
    }
    if (out.cellIds.empty())
    {
      why = "the input has no line or polyline cells (fibers)";
      return false;
    }
    out.view.offsets = out.offsets.data();
    out.view.indices = out.indices.data();
    out.view.numFibers = out.offsets.size() - 1;
  }
  else
  {
    why = "the input is neither a polydata nor an unstructured grid";
    return false;
  }
  const size_t nv = out.view.numVertices();
  for (size_t v = 0; v < nv; ++v)
  {
    const int64_t p = out.view.indices[v];
    if (p < 0 || static_cast<size_t>(p) >= out.view.numPoints)
    {
      why = "a fiber refers to a point that does not exist";
      return false;
    }
  }

  if (labelArray && *labelArray)
  {
    vtkDataArray* a = input->GetCellData()->GetArray(labelArray);
    if (a && a->GetNumberOfComponents() == 1)
    {
      out.labels.resize(out.cellIds.size());
      for (size_t f = 0; f < out.cellIds.size(); ++f)
      {
        const double v = a->GetTuple1(out.cellIds[f]);
        out.labels[f] = std::isfinite(v) ? static_cast<int32_t>(std::lround(v)) : 0;
      }
      out.hasLabels = true;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool GetSurface(vtkPolyData* input, Surface& out, std::string& why)
{
  out = Surface();
  if (!input || !input->GetPoints() || input->GetNumberOfPoints() == 0)
  {
    why = "the surface has no points";
    return false;
  }
  Points pts;
  GetPoints(input, pts);
  out.points = pts.copy.empty() ? std::vector<float>(pts.xyz, pts.xyz + 3 * pts.count) : std::move(pts.copy);
  vtkNew<vtkIdList> ids;
  if (vtkCellArray* polys = input->GetPolys())
  {
    for (polys->InitTraversal(); polys->GetNextCell(ids);)
    {
      for (vtkIdType k = 1; k + 1 < ids->GetNumberOfIds(); ++k)
      {
        out.triangles.insert(out.triangles.end(),
          { static_cast<int64_t>(ids->GetId(0)), static_cast<int64_t>(ids->GetId(k)),
            static_cast<int64_t>(ids->GetId(k + 1)) });
      }
    }
  }
  if (vtkCellArray* strips = input->GetStrips())
  {
    for (strips->InitTraversal(); strips->GetNextCell(ids);)
    {
      for (vtkIdType k = 0; k + 2 < ids->GetNumberOfIds(); ++k)
      {
        const int64_t a = ids->GetId(k), b = ids->GetId(k + 1), c = ids->GetId(k + 2);
        if (k % 2 == 0)
        {
          out.triangles.insert(out.triangles.end(), { a, b, c });
        }
        else
        {
          out.triangles.insert(out.triangles.end(), { b, a, c });
        }
      }
    }
  }
  if (out.triangles.empty())
  {
    why = "the surface has no polygons";
    return false;
  }
  out.view.points = out.points.data();
  out.view.numPoints = out.points.size() / 3;
  out.view.triangles = out.triangles.data();
  out.view.numTriangles = out.triangles.size() / 3;
  return true;
}

//------------------------------------------------------------------------------
be::ProgressCallback Progress(vtkAlgorithm* alg, double lo, double hi)
{
  return [alg, lo, hi](double f) {
    alg->UpdateProgress(lo + (hi - lo) * f);
    return !alg->CheckAbort();
  };
}
}
