/**
 * @class vtkBEFiberHullMapper
 * @brief Draws a fiber hull with Phong shading, cutaways and intersection marking.
 *
 * A vtkCompositePolyDataMapper2 whose helpers (vtkBEFiberHullMapperHelper) splice a
 * per-fragment cutaway into VTK's own surface shader (VTK's Phong lighting, coloring,
 * picking and depth peeling code stay as they are):
 *  - CutawayMode NONE: the plain surface.
 *  - MARKER: everything closer than MarkerRadius (world units) to MarkerPosition is cut away,
 *    a view-independent spherical cut around a point the user placed on the hull.
 *  - VIEW_CENTER: a circle around the viewport centre, radius CutawayRadius times the
 *    viewport's shorter side, with a radial fall-off of CutawaySmoothness times the radius;
 *    it follows the camera.
 *  - VIEW_VECTOR: opacity from |n . v| (normal and view vector): see-through where the hull
 *    faces the viewer (|n . v| >= FacingThreshold), rising smoothly (over CutawaySmoothness)
 *    to opaque where it turns away.
 *  - PLANE: the side of the plane (PlaneOrigin, PlaneNormal) the normal points to is cut away,
 *    and a band PlaneOutlineWidth pixels wide along the cross-section is drawn in
 *    PlaneOutlineColor.
 * "Cut away" means drawn with CutawayOpacity times the hull's opacity (0: removed).
 * Back faces are never culled, so the inner wall of the hull shows through every cut, lit by
 * the flipped normal (VTK's two-sided lighting).
 *
 * With IntersectionMarking on and a point array OverlapArrayName (as written by Bundle
 * Intersection: negative inside the other bundle, the distance to the overlap's outline along
 * the surface), the overlapping part of the hull is drawn with IntersectionOpacity and its
 * outline, IntersectionWidth pixels wide, in IntersectionColor.
 *
 * All of these are uniforms: the setters store values and call no Modified(), so changing
 * them rebuilds no buffer, no shader and re-executes no filter. Renaming the overlap array or
 * switching the marking on/off rebuilds the vertex buffers (not the pipeline).
 */
#ifndef vtkBEFiberHullMapper_h
#define vtkBEFiberHullMapper_h

#include "BundleExplorerRepresentationsModule.h" // for export macro
#include "vtkCompositePolyDataMapper2.h"

#include "vtkDataObject.h"   // for the orientation's data
#include "vtkSmartPointer.h" // for the far-wall depth
#include "vtkWeakPointer.h"  // for the silhouette mapper

#include <string> // for std::string

class vtkBEFiberHullSilhouetteMapper;
class vtkTextureObject;

class BUNDLEEXPLORERREPRESENTATIONS_EXPORT vtkBEFiberHullMapper : public vtkCompositePolyDataMapper2
{
public:
  static vtkBEFiberHullMapper* New();
  vtkTypeMacro(vtkBEFiberHullMapper, vtkCompositePolyDataMapper2);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum CutawayModes
  {
    NONE = 0,
    MARKER = 1,
    VIEW_CENTER = 2,
    VIEW_VECTOR = 3,
    PLANE = 4
  };

  ///@{
  /// One of CutawayModes. Default NONE.
  void SetCutawayMode(int m) { this->CutawayMode = (m < NONE || m > PLANE) ? NONE : m; }
  int GetCutawayMode() const { return this->CutawayMode; }
  ///@}

  ///@{
  /// Marker cutaway: centre (world coordinates, default 0 0 0) and radius (world units,
  /// default 10, >= 0).
  void SetMarkerPosition(double x, double y, double z)
  {
    this->MarkerPosition[0] = x;
    this->MarkerPosition[1] = y;
    this->MarkerPosition[2] = z;
  }
  const double* GetMarkerPosition() const { return this->MarkerPosition; }
  void SetMarkerRadius(double r) { this->MarkerRadius = r > 0.0 ? r : 0.0; }
  double GetMarkerRadius() const { return this->MarkerRadius; }
  ///@}

  ///@{
  /// View-centre cutaway radius as a fraction of the viewport's shorter side, 0 to 1.
  /// Default 0.25.
  void SetCutawayRadius(double r) { this->CutawayRadius = Clamp01(r); }
  double GetCutawayRadius() const { return this->CutawayRadius; }
  ///@}

  ///@{
  /// Width of the soft transition, 0 to 1: for VIEW_CENTER a fraction of the radius, for
  /// VIEW_VECTOR in units of |n . v|. 0 gives a hard edge. Default 0.25.
  void SetCutawaySmoothness(double s) { this->CutawaySmoothness = Clamp01(s); }
  double GetCutawaySmoothness() const { return this->CutawaySmoothness; }
  ///@}

  ///@{
  /// VIEW_VECTOR: |n . v| at and above which the hull is cut away, 0 to 1. Larger values show
  /// more of the hull. Default 0.6.
  void SetFacingThreshold(double t) { this->FacingThreshold = Clamp01(t); }
  double GetFacingThreshold() const { return this->FacingThreshold; }
  ///@}

  ///@{
  /// PLANE: a point of the plane and its normal (world coordinates; the side the normal points
  /// to is cut away). Defaults 0 0 0 and 1 0 0. A zero normal falls back to 1 0 0.
  void SetPlaneOrigin(double x, double y, double z)
  {
    this->PlaneOrigin[0] = x;
    this->PlaneOrigin[1] = y;
    this->PlaneOrigin[2] = z;
  }
  const double* GetPlaneOrigin() const { return this->PlaneOrigin; }
  void SetPlaneNormal(double x, double y, double z);
  const double* GetPlaneNormal() const { return this->PlaneNormal; }
  ///@}

  ///@{
  /// PLANE: color (default yellow 1 1 0) and width in pixels (default 3, 0 turns it off) of
  /// the cross-section outline.
  void SetPlaneOutlineColor(double r, double g, double b)
  {
    this->PlaneOutlineColor[0] = r;
    this->PlaneOutlineColor[1] = g;
    this->PlaneOutlineColor[2] = b;
  }
  const double* GetPlaneOutlineColor() const { return this->PlaneOutlineColor; }
  void SetPlaneOutlineWidth(double w) { this->PlaneOutlineWidth = w > 0.0 ? w : 0.0; }
  double GetPlaneOutlineWidth() const { return this->PlaneOutlineWidth; }
  ///@}

  ///@{
  /// Opacity (times the hull's opacity) of whatever a cutaway cuts away, 0 to 1. 0 removes
  /// it. Default 0.
  void SetCutawayOpacity(double a) { this->CutawayOpacity = Clamp01(a); }
  double GetCutawayOpacity() const { return this->CutawayOpacity; }
  ///@}

  ///@{
  /// Intersection marking on/off (default off), the overlap point array (default "Overlap"),
  /// the opacity of the overlapping region (default 0.2), the outline color (default light
  /// blue 0.55 0.8 1) and its width in pixels (default 3).
  void SetIntersectionMarking(bool on);
  bool GetIntersectionMarking() const { return this->IntersectionMarking; }
  void SetOverlapArrayName(const char* name);
  const char* GetOverlapArrayName() const { return this->OverlapArrayName.c_str(); }
  void SetIntersectionOpacity(double a) { this->IntersectionOpacity = Clamp01(a); }
  double GetIntersectionOpacity() const { return this->IntersectionOpacity; }
  void SetIntersectionColor(double r, double g, double b)
  {
    this->IntersectionColor[0] = r;
    this->IntersectionColor[1] = g;
    this->IntersectionColor[2] = b;
  }
  const double* GetIntersectionColor() const { return this->IntersectionColor; }
  void SetIntersectionWidth(double w) { this->IntersectionWidth = w > 0.0 ? w : 0.0; }
  double GetIntersectionWidth() const { return this->IntersectionWidth; }
  ///@}

  ///@{
  /// Dithered (screen-door) instead of blended partial opacity of cutaways and intersection
  /// marking: a fragment is kept where its opacity exceeds a 4x4 ordered-dither threshold, so
  /// the hull stays in the opaque pass (no depth peeling, much faster on software renderers)
  /// at the price of a stipple pattern. Default off.
  void SetDitheredTransparency(bool on) { this->DitheredTransparency = on; }
  bool GetDitheredTransparency() const { return this->DitheredTransparency; }
  ///@}

  ///@{
  /// Fragments whose cutaway opacity factor is below this are dropped. 0 (default) for
  /// drawing; the silhouette pass's depth image uses 0.5, so that silhouettes follow what
  /// is seen rather than faded-out surface. Not copied by CopyHullSettings.
  void SetAlphaCut(double a) { this->AlphaCut = Clamp01(a); }
  double GetAlphaCut() const { return this->AlphaCut; }
  ///@}

  /// True when the current settings can give fragments an opacity between 0 and 1 (the
  /// representation then sends the hull to the translucent pass).
  bool NeedsTranslucency() const;

  /// True when the current settings give fragments an opacity between 0 and 1, drawn
  /// blended or, with DitheredTransparency, dithered.
  bool HasPartialOpacity() const;

  ///@{
  /// The view-centre and view-vector cuts act on the hull's outward-facing wall. With
  /// FarWallOnly on (default) they act on every wall but the farthest: back faces in front
  /// of the hull's far wall (the inner sides of folds of the near wall) are cut like the
  /// outer wall, so only the far wall stays behind the fibers. Needs FarDepth for the frame.
  void SetFarWallOnly(bool on) { this->FarWallOnly = on; }
  bool GetFarWallOnly() const { return this->FarWallOnly; }
  /// Whether this frame's settings cut folds (FarWallOnly with a view-dependent cut).
  bool CutsFolds() const
  {
    return this->FarWallOnly &&
      (this->CutawayMode == VIEW_CENTER || this->CutawayMode == VIEW_VECTOR);
  }
  /// The hull's farthest depth per pixel for this frame (a depth texture of the renderer's
  /// tiled size, set by the silhouette mapper before the hull draws; null: none, folds are
  /// not cut). Not a user setting, not copied by CopyHullSettings.
  void SetFarDepth(vtkTextureObject* t);
  vtkTextureObject* GetFarDepth() const;
  ///@}

  ///@{
  /// Whether the hull's outer wall shows as back faces: a closed surface wound inward (its
  /// signed volume is negative), or an outward one that the actor's matrix mirrors (negative
  /// determinant). The view cuts act on the outer wall, and the far-wall pass and the blended
  /// route's wall order follow it. An open surface (its signed volume depends on the point it
  /// is taken from) counts as outward. The data that decides is OrientationData where set
  /// (the whole hull, where this mapper draws one rank's piece of it), else the input;
  /// computed again only when that data changes.
  bool OuterWallBackFacing(vtkActor* act);
  void SetOrientationData(vtkDataObject* d) { this->OrientationData = d; }
  ///@}

  /// True when the current settings can make back faces (the inner wall) partly
  /// transparent too, not only the outer wall (marker and plane cuts with a cutaway
  /// opacity, intersection marking).
  bool BackFacesCanBeTranslucent() const;

  ///@{
  /// Which fragments a draw keeps (set by the silhouette mapper for the blended route; not a
  /// user setting, not copied by CopyHullSettings): ALL_FRAGMENTS (default), OPAQUE_ONLY
  /// (what ends fully opaque, outlines included) or TRANSLUCENT_ONLY (opacity strictly
  /// between 0 and 1).
  enum RenderLayers
  {
    ALL_FRAGMENTS = 0,
    OPAQUE_ONLY = 1,
    TRANSLUCENT_ONLY = 2
  };
  void SetRenderLayer(int layer) { this->RenderLayer = layer; }
  int GetRenderLayer() const { return this->RenderLayer; }
  ///@}

  /// The view-centre cut in pixels of the whole image (tile-aware: large screenshots render
  /// in tiles): its centre and radius (without the soft edge), and the offset that takes the
  /// current framebuffer's pixel coordinates (gl_FragCoord) to the whole image's, for the
  /// current GL viewport. Needs the renderer's context current.
  void ViewCenterCircle(vtkRenderer* ren, double center[2], double& radius, double offset[2]) const;

  /// Copies every cutaway and marking setting from another hull mapper.
  void CopyHullSettings(vtkBEFiberHullMapper* other);

  ///@{
  /// How often this mapper's helpers generated shader code and built vertex buffers (for
  /// tests: a cutaway change must change neither).
  int GetShaderBuilds() const { return this->ShaderBuilds; }
  int GetBufferBuilds() const { return this->BufferBuilds; }
  void CountShaderBuild() { ++this->ShaderBuilds; }
  void CountBufferBuild() { ++this->BufferBuilds; }
  ///@}

  ///@{
  /// The silhouette mapper that may take over this mapper's opaque draw (not owned): when
  /// it says so for a frame, the hull is drawn into its offscreen image and composited
  /// together with the silhouettes (one hull draw for both; see
  /// vtkBEFiberHullSilhouetteMapper::RenderDeferred). RenderDirect draws as VTK would.
  void SetSilhouettes(vtkBEFiberHullSilhouetteMapper* s);
  void Render(vtkRenderer* ren, vtkActor* act) override;
  void RenderDirect(vtkRenderer* ren, vtkActor* act) { this->Superclass::Render(ren, act); }
  ///@}

  /// When the overlap upload settings last changed (helpers rebuild their buffers after it).
  vtkMTimeType GetOverlapTime() const { return this->OverlapTime.GetMTime(); }

protected:
  vtkBEFiberHullMapper();
  ~vtkBEFiberHullMapper() override;

  vtkCompositeMapperHelper2* CreateHelper() override;

  static double Clamp01(double v) { return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v); }

  int CutawayMode = NONE;
  double MarkerPosition[3] = { 0.0, 0.0, 0.0 };
  double MarkerRadius = 10.0;
  double CutawayRadius = 0.25;
  double CutawaySmoothness = 0.25;
  double FacingThreshold = 0.6;
  double PlaneOrigin[3] = { 0.0, 0.0, 0.0 };
  double PlaneNormal[3] = { 1.0, 0.0, 0.0 };
  double PlaneOutlineColor[3] = { 1.0, 1.0, 0.0 };
  double PlaneOutlineWidth = 3.0;
  double CutawayOpacity = 0.0;
  bool IntersectionMarking = false;
  std::string OverlapArrayName = "Overlap";
  double IntersectionOpacity = 0.2;
  double IntersectionColor[3] = { 0.55, 0.8, 1.0 };
  double IntersectionWidth = 3.0;
  double AlphaCut = 0.0;
  int RenderLayer = ALL_FRAGMENTS;
  bool DitheredTransparency = false;
  int ShaderBuilds = 0;
  int BufferBuilds = 0;
  vtkTimeStamp OverlapTime;
  vtkWeakPointer<vtkBEFiberHullSilhouetteMapper> Silhouettes;
  bool FarWallOnly = true;
  vtkSmartPointer<vtkTextureObject> FarDepth;
  vtkWeakPointer<vtkDataObject> OrientationData;
  // the last data whose orientation was computed, its MTime, and the result (-1 inward)
  vtkWeakPointer<vtkDataObject> OrientedData;
  vtkMTimeType OrientedTime = 0;
  int Orientation = 1;
  int DataOrientation();

private:
  vtkBEFiberHullMapper(const vtkBEFiberHullMapper&) = delete;
  void operator=(const vtkBEFiberHullMapper&) = delete;
};

#endif
