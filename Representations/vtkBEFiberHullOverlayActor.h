/**
 * @class vtkBEFiberHullOverlayActor
 * @brief The Fiber Hull representation's second actor: silhouettes, and the blended route.
 *
 * Carries a vtkBEFiberHullSilhouetteMapper. It sits before the hull's own actor in the
 * renderer, so in the opaque stage it first decides how this frame draws a partly
 * transparent hull (vtkBEFiberHullSilhouetteMapper::PrepareFrame), then draws the
 * silhouettes; after the opaque and translucent stages, in the stage VTK gives every prop
 * for volumetric geometry, it blends the hull's partly transparent fragments when the
 * frame takes the blended route (vtkBEFiberHullSilhouetteMapper::RenderBlended).
 */
#ifndef vtkBEFiberHullOverlayActor_h
#define vtkBEFiberHullOverlayActor_h

#include "BundleExplorerRepresentationsModule.h" // for export macro
#include "vtkOpenGLActor.h"

class BUNDLEEXPLORERREPRESENTATIONS_EXPORT vtkBEFiberHullOverlayActor : public vtkOpenGLActor
{
public:
  static vtkBEFiberHullOverlayActor* New();
  vtkTypeMacro(vtkBEFiberHullOverlayActor, vtkOpenGLActor);

  int RenderOpaqueGeometry(vtkViewport* vp) override;
  /// The hull actor's bounds (placement included), so that this actor is culled exactly
  /// when the hull is.
  double* GetBounds() override;
  using vtkOpenGLActor::GetBounds;
  int RenderVolumetricGeometry(vtkViewport* vp) override;

protected:
  vtkBEFiberHullOverlayActor() = default;
  ~vtkBEFiberHullOverlayActor() override = default;

private:
  vtkBEFiberHullOverlayActor(const vtkBEFiberHullOverlayActor&) = delete;
  void operator=(const vtkBEFiberHullOverlayActor&) = delete;
};

#endif
