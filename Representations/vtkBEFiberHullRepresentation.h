/**
 * @class vtkBEFiberHullRepresentation
 * @brief ParaView's surface representation of a fiber hull with cutaways and silhouettes.
 *
 * A vtkGeometryRepresentationWithFaces (the class of ParaView's SurfaceRepresentation proxy)
 * whose mappers are vtkBEFiberHullMapper (Phong shading, the cutaway modes, plane outline,
 * intersection marking), plus a second, opaque, non-pickable actor whose
 * vtkBEFiberHullSilhouetteMapper draws screen-space silhouettes from the hull's depth.
 * Coloring, opacity, picking, LOD and parallel rendering work as for "Surface". The XML
 * (ServerManager/BundleExplorerRepresentations.xml) adds it to the geometry representation as
 * the representation type "Fiber Hull".
 *
 * Every setter here only stores values in the mappers: no Modified() on this representation,
 * so changing a cutaway re-executes no filter and rebuilds no buffer. Settings that can give
 * fragments an opacity between 0 and 1 send the hull to the translucent pass
 * (ForceTranslucent), where ParaView's depth peeling orders it against other translucent
 * geometry.
 */
#ifndef vtkBEFiberHullRepresentation_h
#define vtkBEFiberHullRepresentation_h

#include "BundleExplorerRepresentationsModule.h" // for export macro
#include "vtkGeometryRepresentationWithFaces.h"

class vtkActor;
class vtkBEFiberHullMapper;
class vtkBEFiberHullSilhouetteMapper;

class BUNDLEEXPLORERREPRESENTATIONS_EXPORT vtkBEFiberHullRepresentation
  : public vtkGeometryRepresentationWithFaces
{
public:
  static vtkBEFiberHullRepresentation* New();
  vtkTypeMacro(vtkBEFiberHullRepresentation, vtkGeometryRepresentationWithFaces);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// See vtkBEFiberHullMapper for meanings and defaults.
  void SetCutawayMode(int m);
  int GetCutawayMode();
  void SetMarkerPosition(double x, double y, double z);
  void SetMarkerRadius(double r);
  void SetCutawayRadius(double r);
  void SetCutawaySmoothness(double s);
  void SetFacingThreshold(double t);
  void SetPlaneOrigin(double x, double y, double z);
  void SetPlaneNormal(double x, double y, double z);
  void SetPlaneOutlineColor(double r, double g, double b);
  void SetPlaneOutlineWidth(double w);
  void SetCutawayOpacity(double a);
  void SetIntersectionMarking(bool on);
  void SetOverlapArrayName(const char* name);
  void SetIntersectionOpacity(double a);
  void SetIntersectionColor(double r, double g, double b);
  void SetIntersectionWidth(double w);
  void SetDitheredTransparency(bool on);
  void SetFarWallOnly(bool on);
  ///@}

  ///@{
  /// Silhouettes: width in pixels (0 off, default 1.5), color (default black) and the
  /// relative depth jump that counts as an edge (default 0.02).
  void SetSilhouetteWidth(double w);
  void SetSilhouetteColor(double r, double g, double b);
  void SetSilhouetteDepthThreshold(double t);
  ///@}

  ///@{
  /// Partial opacity always through ParaView's depth peeling, also when this hull is the
  /// only translucent object (where it is otherwise blended after the opaque pass, see
  /// vtkBEFiberHullSilhouetteMapper::PrepareFrame). Default off. The route the last frame
  /// took: 0 opaque, 1 blended, 2 depth peeling (for tests).
  void SetAlwaysDepthPeel(bool on);
  int GetTranslucencyRoute();
  /// How the last frame drew the silhouettes (vtkBEFiberHullSilhouetteMapper::GetSilhouettePass).
  int GetSilhouettePass();
  ///@}

  void SetVisibility(bool val) override;

  /// Besides the superclass's delivery, the hull goes to every rendering process a second
  /// time (port 1, full and LOD) for the silhouette pass only: a rank that sees only its piece
  /// would draw a silhouette along the split.
  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  ///@{
  /// Shader-code generations and vertex-buffer builds of the full-resolution hull mapper so
  /// far (on the rendering process). For tests.
  int GetShaderBuilds();
  int GetBufferBuilds();
  ///@}

  /// The hull mapper (full resolution), for tests and the benchmark.
  vtkBEFiberHullMapper* GetHullMapper();

protected:
  vtkBEFiberHullRepresentation();
  ~vtkBEFiberHullRepresentation() override;

  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;

  /// Sends the hull to the translucent pass when the settings need it.
  void UpdateTranslucency();

  vtkActor* SilhouetteActor;
  vtkBEFiberHullSilhouetteMapper* SilhouetteMapper;

private:
  vtkBEFiberHullRepresentation(const vtkBEFiberHullRepresentation&) = delete;
  void operator=(const vtkBEFiberHullRepresentation&) = delete;
};

#endif
