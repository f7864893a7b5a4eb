#include "vtkBEFiberHullMapper.h"

#include "vtkBEDataLeaves.h"
#include "vtkBEFiberHullMapperHelper.h"
#include "vtkBEFiberHullSilhouetteMapper.h"

#include "vtkActor.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTextureObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkRenderer.h"
#include "vtk_glew.h"

#include <algorithm>

#include <cmath>
#include <vector>

//------------------------------------------------------------------------------
vtkStandardNewMacro(vtkBEFiberHullMapper);

//------------------------------------------------------------------------------
vtkBEFiberHullMapper::vtkBEFiberHullMapper()
{
  this->OverlapTime.Modified();
}

//------------------------------------------------------------------------------
vtkBEFiberHullMapper::~vtkBEFiberHullMapper() = default;

//------------------------------------------------------------------------------
vtkCompositeMapperHelper2* vtkBEFiberHullMapper::CreateHelper()
{
  return vtkBEFiberHullMapperHelper::New();
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapper::SetPlaneNormal(double x, double y, double z)
{
  const double n = std::sqrt(x * x + y * y + z * z);
  if (!(n > 1e-12))
  {
    x = 1.0;
    y = z = 0.0;
  }
  else
  {
    x /= n;
    y /= n;
    z /= n;
  }
  this->PlaneNormal[0] = x;
  this->PlaneNormal[1] = y;
  this->PlaneNormal[2] = z;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapper::SetIntersectionMarking(bool on)
{
  if (on != this->IntersectionMarking)
  {
    this->IntersectionMarking = on;
    // the helpers upload (or drop) the overlap attribute; the data did not change
    this->OverlapTime.Modified();
  }
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapper::SetOverlapArrayName(const char* name)
{
  std::string value = name ? name : "";
  if (value != this->OverlapArrayName)
  {
    this->OverlapArrayName = value;
    this->OverlapTime.Modified();
  }
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullMapper::NeedsTranslucency() const
{
  return !this->DitheredTransparency && this->HasPartialOpacity();
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullMapper::HasPartialOpacity() const
{
  if (this->IntersectionMarking && this->IntersectionOpacity > 0.0 &&
    this->IntersectionOpacity < 1.0)
  {
    return true;
  }
  switch (this->CutawayMode)
  {
    case MARKER:
    case PLANE:
      return this->CutawayOpacity > 0.0 && this->CutawayOpacity < 1.0;
    case VIEW_CENTER:
      return this->CutawaySmoothness > 0.0 ||
        (this->CutawayOpacity > 0.0 && this->CutawayOpacity < 1.0);
    case VIEW_VECTOR:
      return true;
    default:
      return false;
  }
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullMapper::BackFacesCanBeTranslucent() const
{
  if (this->DitheredTransparency)
  {
    return false;
  }
  if (this->IntersectionMarking && this->IntersectionOpacity > 0.0 &&
    this->IntersectionOpacity < 1.0)
  {
    return true;
  }
  return (this->CutawayMode == MARKER || this->CutawayMode == PLANE) &&
    this->CutawayOpacity > 0.0 && this->CutawayOpacity < 1.0;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapper::ViewCenterCircle(
  vtkRenderer* ren, double center[2], double& radius, double offset[2]) const
{
  vtkOpenGLRenderWindow* win = static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow());
  // the whole image: vtkWindow::GetSize() is already the window's size times its tile scale
  int* winSize = win->GetSize();
  double tileVP[4];
  win->GetTileViewport(tileVP);
  const double full[2] = { static_cast<double>(winSize[0]), static_cast<double>(winSize[1]) };
  int w, h, x0, y0;
  ren->GetTiledSizeAndOrigin(&w, &h, &x0, &y0);
  int glvp[4];
  win->GetState()->vtkglGetIntegerv(GL_VIEWPORT, glvp);
  offset[0] = tileVP[0] * full[0] + x0 - glvp[0];
  offset[1] = tileVP[1] * full[1] + y0 - glvp[1];
  const double* vp = ren->GetViewport();
  center[0] = 0.5 * (vp[0] + vp[2]) * full[0];
  center[1] = 0.5 * (vp[1] + vp[3]) * full[1];
  const double shortSide = std::min((vp[2] - vp[0]) * full[0], (vp[3] - vp[1]) * full[1]);
  radius = this->CutawayRadius * shortSide;
}

//------------------------------------------------------------------------------
namespace
{
// The polygons' and strips' triangles of every polydata in d (a leaf of a composite too).
template <typename F>
void ForEachTriangle(vtkDataObject* d, F&& f)
{
  for (vtkPolyData* pd : vtkBEDataLeaves<vtkPolyData>(d))
  {
    vtkPoints* pts = pd->GetPoints();
    if (!pts)
    {
      continue;
    }
    double a[3], b[3], c[3];
    vtkIdType n;
    const vtkIdType* ids;
    auto polys = vtk::TakeSmartPointer(pd->GetPolys()->NewIterator());
    for (polys->GoToFirstCell(); !polys->IsDoneWithTraversal(); polys->GoToNextCell())
    {
      polys->GetCurrentCell(n, ids);
      for (vtkIdType k = 1; k + 1 < n; ++k) // (a fan)
      {
        pts->GetPoint(ids[0], a);
        pts->GetPoint(ids[k], b);
        pts->GetPoint(ids[k + 1], c);
        f(a, b, c);
      }
    }
    auto strips = vtk::TakeSmartPointer(pd->GetStrips()->NewIterator());
    for (strips->GoToFirstCell(); !strips->IsDoneWithTraversal(); strips->GoToNextCell())
    {
      strips->GetCurrentCell(n, ids);
      for (vtkIdType k = 0; k + 2 < n; ++k) // (every other triangle of a strip turns back)
      {
        pts->GetPoint(ids[k], a);
        pts->GetPoint(ids[k % 2 ? k + 2 : k + 1], b);
        pts->GetPoint(ids[k % 2 ? k + 1 : k + 2], c);
        f(a, b, c);
      }
    }
  }
}
}

//------------------------------------------------------------------------------
int vtkBEFiberHullMapper::DataOrientation()
{
  vtkDataObject* d = this->OrientationData ? this->OrientationData.Get() : this->GetInputDataObject(0, 0);
  if (!d)
  {
    return 1;
  }
  if (d == this->OrientedData.Get() && d->GetMTime() == this->OrientedTime)
  {
    return this->Orientation;
  }
  // The signed volume against two points, the bounds' corners: a closed surface encloses the
  // same volume from anywhere, an open one does not (then it counts as outward).
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (vtkPolyData* pd : vtkBEDataLeaves<vtkPolyData>(d))
  {
    if (pd->GetNumberOfPoints() == 0)
    {
      continue;
    }
    double b[6];
    pd->GetBounds(b); // (cached by the data)
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], b[2 * k]);
      hi[k] = std::max(hi[k], b[2 * k + 1]);
    }
  }
  double vol[2] = { 0.0, 0.0 };
  double scale = 0.0; // (the sum of the terms' sizes: what rounding is relative to)
  ForEachTriangle(d, [&](const double* a, const double* b, const double* c) {
    for (int r = 0; r < 2; ++r)
    {
      const double* o = r ? hi : lo;
      const double u[3] = { a[0] - o[0], a[1] - o[1], a[2] - o[2] };
      const double v[3] = { b[0] - o[0], b[1] - o[1], b[2] - o[2] };
      const double w[3] = { c[0] - o[0], c[1] - o[1], c[2] - o[2] };
      const double t = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
        u[2] * (v[0] * w[1] - v[1] * w[0]);
      vol[r] += t;
      scale += std::abs(t);
    }
  });
  const bool closed = std::abs(vol[0] - vol[1]) <= 1e-6 * scale;
  this->Orientation = closed && vol[0] < 0.0 ? -1 : 1;
  this->OrientedData = d;
  this->OrientedTime = d->GetMTime();
  return this->Orientation;
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullMapper::OuterWallBackFacing(vtkActor* act)
{
  const bool mirrored = act && act->GetMatrix()->Determinant() < 0.0;
  return (this->DataOrientation() < 0) != mirrored;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapper::SetFarDepth(vtkTextureObject* t)
{
  this->FarDepth = t;
}

//------------------------------------------------------------------------------
vtkTextureObject* vtkBEFiberHullMapper::GetFarDepth() const
{
  return this->FarDepth;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapper::SetSilhouettes(vtkBEFiberHullSilhouetteMapper* s)
{
  this->Silhouettes = s;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapper::Render(vtkRenderer* ren, vtkActor* act)
{
  if (this->Silhouettes && ren->GetSelector())
  {
    // a selection render cuts the folds as the screen does (the far wall's depth first), so
    // a pick through a view cut hits what shows there
    this->Silhouettes->PrepareSelection(ren, this);
  }
  else if (this->Silhouettes && this->Silhouettes->RenderDeferred(ren, act, this))
  {
    return;
  }
  this->Superclass::Render(ren, act);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapper::CopyHullSettings(vtkBEFiberHullMapper* o)
{
  this->SetCutawayMode(o->CutawayMode);
  this->SetMarkerPosition(o->MarkerPosition[0], o->MarkerPosition[1], o->MarkerPosition[2]);
  this->SetMarkerRadius(o->MarkerRadius);
  this->SetCutawayRadius(o->CutawayRadius);
  this->SetCutawaySmoothness(o->CutawaySmoothness);
  this->SetFacingThreshold(o->FacingThreshold);
  this->SetPlaneOrigin(o->PlaneOrigin[0], o->PlaneOrigin[1], o->PlaneOrigin[2]);
  this->SetPlaneNormal(o->PlaneNormal[0], o->PlaneNormal[1], o->PlaneNormal[2]);
  this->SetPlaneOutlineColor(
    o->PlaneOutlineColor[0], o->PlaneOutlineColor[1], o->PlaneOutlineColor[2]);
  this->SetPlaneOutlineWidth(o->PlaneOutlineWidth);
  this->SetCutawayOpacity(o->CutawayOpacity);
  this->SetIntersectionMarking(o->IntersectionMarking);
  this->SetOverlapArrayName(o->OverlapArrayName.c_str());
  this->SetIntersectionOpacity(o->IntersectionOpacity);
  this->SetIntersectionColor(
    o->IntersectionColor[0], o->IntersectionColor[1], o->IntersectionColor[2]);
  this->SetIntersectionWidth(o->IntersectionWidth);
  this->SetDitheredTransparency(o->DitheredTransparency);
  this->SetFarWallOnly(o->FarWallOnly);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CutawayMode: " << this->CutawayMode << "\n";
  os << indent << "MarkerPosition: " << this->MarkerPosition[0] << " " << this->MarkerPosition[1]
     << " " << this->MarkerPosition[2] << "\n";
  os << indent << "MarkerRadius: " << this->MarkerRadius << "\n";
  os << indent << "CutawayRadius: " << this->CutawayRadius << "\n";
  os << indent << "CutawaySmoothness: " << this->CutawaySmoothness << "\n";
  os << indent << "FacingThreshold: " << this->FacingThreshold << "\n";
  os << indent << "PlaneOrigin: " << this->PlaneOrigin[0] << " " << this->PlaneOrigin[1] << " "
     << this->PlaneOrigin[2] << "\n";
  os << indent << "PlaneNormal: " << this->PlaneNormal[0] << " " << this->PlaneNormal[1] << " "
     << this->PlaneNormal[2] << "\n";
  os << indent << "PlaneOutlineWidth: " << this->PlaneOutlineWidth << "\n";
  os << indent << "CutawayOpacity: " << this->CutawayOpacity << "\n";
  os << indent << "IntersectionMarking: " << this->IntersectionMarking << "\n";
  os << indent << "OverlapArrayName: " << this->OverlapArrayName << "\n";
  os << indent << "IntersectionOpacity: " << this->IntersectionOpacity << "\n";
  os << indent << "IntersectionWidth: " << this->IntersectionWidth << "\n";
  os << indent << "DitheredTransparency: " << this->DitheredTransparency << "\n";
}
