/**
 * @class vtkBEStreamtubesMapper
 * @brief Draws polylines as shaded streamtubes built by a geometry shader.
 *
 * A vtkCompositePolyDataMapper2 whose helpers (vtkBEStreamtubesMapperHelper) send the
 * polylines' segments as GL_LINES; a geometry shader turns each segment into one
 * view-oriented quad and the fragment shader ray-casts, through it, the segment's piece of
 * tube of radius TubeRadius (world units): the cylinder cut by the miter planes of its joints,
 * plus round caps at polyline ends and spheres at sharp joints. The fragments' depth follows
 * the round surface, so tubes intersect each other and surfaces correctly, in one of two ways
 * (DepthMode): the strip folded towards the eye onto the tube (within 0.074 radii, 0.207 for
 * tubes under 4 pixels in radius), which keeps the depth test ahead of shading, or the
 * ray-cast hit's depth written per fragment (exact, but no hidden fragment is then rejected
 * before it is shaded: slower for dense bundles). AUTOMATIC, the default, takes the fold where
 * the tubes are under 4 pixels in radius at the centre of their bounds (its error is then
 * under a pixel) and exact depth for wider tubes, whose polygonal intersection curves would
 * show. See the README. It shades the exact normal
 * with the renderer's lights (VTK's own lighting code) and draws a black outline band along the
 * silhouette. See Representations/README.md.
 *
 * Vertices, polygons and strips of the input are drawn exactly as vtkCompositePolyDataMapper2
 * draws them, so non-line input keeps the usual surface look. Point picking, and lines with
 * RenderLinesAsTubes on, also fall back to VTK's own line drawing.
 *
 * TubeRadius, OutlineWidth and MaxDistance are shader uniforms: changing them neither
 * modifies this mapper nor rebuilds any buffer or shader. ColorCoding and DepthMode select a compiled
 * variant of the shader (llvmpipe runs both sides of every branch): changing it recompiles the
 * shader once, nothing else. Changing the names of the ISMI or distance arrays rebuilds the
 * vertex buffers. None of these calls Modified(), so no pipeline re-executes.
 */
#ifndef vtkBEStreamtubesMapper_h
#define vtkBEStreamtubesMapper_h

#include "BundleExplorerRepresentationsModule.h" // for export macro
#include "vtkCompositePolyDataMapper2.h"

#include <string> // for std::string

class BUNDLEEXPLORERREPRESENTATIONS_EXPORT vtkBEStreamtubesMapper
  : public vtkCompositePolyDataMapper2
{
public:
  static vtkBEStreamtubesMapper* New();
  vtkTypeMacro(vtkBEStreamtubesMapper, vtkCompositePolyDataMapper2);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// How the tubes are colored. COLOR_MAP is the mapper's usual coloring (solid color or the
  /// selected array through the lookup table).
  enum ColorCodings
  {
    COLOR_MAP = 0,
    DIRECTION = 1,    ///< |tangent| as RGB (x red, y green, z blue), from model coordinates
    ISMI = 2,         ///< ISMI array: 0 isotropic white, 1 single fiber yellow, 2 multiple red
    HULL_DISTANCE = 3 ///< |distance| array: red at 0 to white at MaxDistance and beyond
  };

  ///@{
  /// Tube radius in world (model) units. Default 0.25. Uniform only: no Modified().
  void SetTubeRadius(double r) { this->TubeRadius = r > 0.0 ? r : 0.0; }
  double GetTubeRadius() const { return this->TubeRadius; }
  ///@}

  ///@{
  /// Width of the black outline band as a fraction of the tube radius, 0 (off) to 1.
  /// Default 0.15. Uniform only.
  void SetOutlineWidth(double w) { this->OutlineWidth = w < 0.0 ? 0.0 : (w > 1.0 ? 1.0 : w); }
  double GetOutlineWidth() const { return this->OutlineWidth; }
  ///@}

  ///@{
  /// One of ColorCodings. Default COLOR_MAP. Selects a shader variant (no Modified()).
  void SetColorCoding(int c) { this->ColorCoding = (c < COLOR_MAP || c > HULL_DISTANCE) ? COLOR_MAP : c; }
  int GetColorCoding() const { return this->ColorCoding; }
  ///@}

  /// How fragments get their depth (see the class comment).
  enum DepthModes
  {
    DEPTH_AUTOMATIC = 0, ///< FOLDED for tubes under 4 px in radius on screen, else EXACT
    DEPTH_FOLDED = 1,    ///< the folded strip's rasterized depth
    DEPTH_EXACT = 2      ///< gl_FragDepth of the ray-cast hit
  };

  ///@{
  /// One of DepthModes. Default DEPTH_AUTOMATIC. Selects a shader variant (no Modified()).
  void SetDepthMode(int m) { this->DepthMode = (m < DEPTH_AUTOMATIC || m > DEPTH_EXACT) ? DEPTH_AUTOMATIC : m; }
  int GetDepthMode() const { return this->DepthMode; }
  ///@}

  /// Radius (pixels) below which DEPTH_AUTOMATIC folds.
  static constexpr double AutomaticFoldPixels = 4.0;

  ///@{
  /// Distance at which the HULL_DISTANCE coding reaches white. Default 5. Uniform only.
  void SetMaxDistance(double d) { this->MaxDistance = d > 1e-12 ? d : 1e-12; }
  double GetMaxDistance() const { return this->MaxDistance; }
  ///@}

  ///@{
  /// Point arrays read by the ISMI and HULL_DISTANCE codings. Defaults "ISMI" and
  /// "HullDistance". A missing array draws the lookup table's NaN color (grey without one).
  void SetISMIArrayName(const char* name);
  const char* GetISMIArrayName() const { return this->ISMIArrayName.c_str(); }
  void SetDistanceArrayName(const char* name);
  const char* GetDistanceArrayName() const { return this->DistanceArrayName.c_str(); }
  ///@}

  /// When the value arrays were last renamed (helpers rebuild their buffers after it).
  vtkMTimeType GetValueArraysTime() const { return this->ValueArraysTime.GetMTime(); }

  /// Bytes of vertex and index buffers this mapper's helpers hold on the GPU (0 before the
  /// first render). For the benchmark.
  size_t GetGPUBufferBytes();

protected:
  vtkBEStreamtubesMapper();
  ~vtkBEStreamtubesMapper() override;

  vtkCompositeMapperHelper2* CreateHelper() override;

  /// The superclass's bounds grown by TubeRadius: the actor's bounds then hold the tubes,
  /// for the renderer's clipping range and IceT's per-rank screen regions (which crop
  /// whatever lies outside them). Follows radius changes without Modified().
  void ComputeBounds() override;
  double PointBounds[6];
  bool HavePointBounds = false;

  double TubeRadius = 0.25;
  double OutlineWidth = 0.15;
  int ColorCoding = COLOR_MAP;
  int DepthMode = DEPTH_AUTOMATIC;
  double MaxDistance = 5.0;
  std::string ISMIArrayName = "ISMI";
  std::string DistanceArrayName = "HullDistance";
  vtkTimeStamp ValueArraysTime;

private:
  vtkBEStreamtubesMapper(const vtkBEStreamtubesMapper&) = delete;
  void operator=(const vtkBEStreamtubesMapper&) = delete;
};

#endif
