#include "vtkBEFiberHullOverlayActor.h"

#include "vtkBEFiberHullSilhouetteMapper.h"

#include "vtkObjectFactory.h"
#include "vtkPVLODActor.h"
#include "vtkRenderer.h"

#include <algorithm>

//------------------------------------------------------------------------------
vtkStandardNewMacro(vtkBEFiberHullOverlayActor);

//------------------------------------------------------------------------------
int vtkBEFiberHullOverlayActor::RenderOpaqueGeometry(vtkViewport* vp)
{
  auto* ren = vtkRenderer::SafeDownCast(vp);
  if (auto* m = vtkBEFiberHullSilhouetteMapper::SafeDownCast(this->Mapper))
  {
    if (ren)
    {
      m->PrepareFrame(ren, this);
    }
  }
  return this->Superclass::RenderOpaqueGeometry(vp);
}

//------------------------------------------------------------------------------
int vtkBEFiberHullOverlayActor::RenderVolumetricGeometry(vtkViewport* vp)
{
  auto* ren = vtkRenderer::SafeDownCast(vp);
  auto* m = vtkBEFiberHullSilhouetteMapper::SafeDownCast(this->Mapper);
  return ren && m && m->RenderBlended(ren) ? 1 : 0;
}

//------------------------------------------------------------------------------
double* vtkBEFiberHullOverlayActor::GetBounds()
{
  auto* m = vtkBEFiberHullSilhouetteMapper::SafeDownCast(this->Mapper);
  if (m && m->GetHullActor())
  {
    const double* b = m->GetHullActor()->GetBounds();
    if (b)
    {
      std::copy(b, b + 6, this->Bounds);
      return this->Bounds;
    }
  }
  return this->Superclass::GetBounds();
}
