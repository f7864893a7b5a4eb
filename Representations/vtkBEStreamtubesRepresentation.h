/**
 * @class vtkBEStreamtubesRepresentation
 * @brief ParaView's surface representation with polylines drawn as streamtubes.
 *
 * A vtkGeometryRepresentationWithFaces (the class of ParaView's SurfaceRepresentation proxy)
 * whose mappers are vtkBEStreamtubesMapper, so coloring by arrays, lookup tables, scalar bars,
 * opacity, selection, picking, LOD and parallel rendering all work as for "Surface". The XML
 * (ServerManager/BundleExplorerRepresentations.xml) adds it to the geometry representation as
 * the representation type "Streamtubes".
 *
 * The streamtube parameters are forwarded to both mappers without calling Modified() on this
 * representation: changing them re-executes no filter and rebuilds no buffer; the next render
 * picks up the new uniforms.
 */
#ifndef vtkBEStreamtubesRepresentation_h
#define vtkBEStreamtubesRepresentation_h

#include "BundleExplorerRepresentationsModule.h" // for export macro
#include "vtkGeometryRepresentationWithFaces.h"

class BUNDLEEXPLORERREPRESENTATIONS_EXPORT vtkBEStreamtubesRepresentation
  : public vtkGeometryRepresentationWithFaces
{
public:
  static vtkBEStreamtubesRepresentation* New();
  vtkTypeMacro(vtkBEStreamtubesRepresentation, vtkGeometryRepresentationWithFaces);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Tube radius in world units. Default 0.25.
  void SetTubeRadius(double r);
  double GetTubeRadius();
  ///@}

  ///@{
  /// Outline band width as a fraction of the radius; 0 turns the outline off. Default 0.15.
  void SetOutlineWidth(double w);
  double GetOutlineWidth();
  ///@}

  ///@{
  /// vtkBEStreamtubesMapper::ColorCodings: 0 color map (ParaView's coloring), 1 direction,
  /// 2 ISMI, 3 hull distance. Default 0.
  void SetColorCoding(int c);
  int GetColorCoding();
  ///@}

  ///@{
  /// vtkBEStreamtubesMapper::DepthModes: 0 automatic (default), 1 folded strip, 2 exact.
  void SetDepthMode(int m);
  int GetDepthMode();
  ///@}

  ///@{
  /// Distance at which the hull-distance coding reaches white. Default 5.
  void SetMaxDistance(double d);
  double GetMaxDistance();
  ///@}

  ///@{
  /// Point arrays read by the ISMI and hull-distance codings. Defaults "ISMI", "HullDistance".
  void SetISMIArrayName(const char* name);
  const char* GetISMIArrayName();
  void SetDistanceArrayName(const char* name);
  const char* GetDistanceArrayName();
  ///@}

  /// Ignored: the lines already are tubes. (The property is shared with the other geometry
  /// representations; VTK's tube imitation would replace the streamtubes by wide lines. It
  /// still applies to the selection highlight: see the README.)
  void SetRenderLinesAsTubes(bool) override {}

  /// GPU vertex and index buffer bytes of the full-resolution mapper (0 before the first
  /// render; on the rendering process only). Reported by the benchmark.
  double GetGPUBufferBytes();

  /// As the superclass, but the bounds reported to the view (camera reset, clipping range,
  /// and IceT's per-rank screen regions, which crop anything outside them) grow by the
  /// tube radius: the tubes reach that far beyond the points.
  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

protected:
  vtkBEStreamtubesRepresentation();
  ~vtkBEStreamtubesRepresentation() override;

private:
  vtkBEStreamtubesRepresentation(const vtkBEStreamtubesRepresentation&) = delete;
  void operator=(const vtkBEStreamtubesRepresentation&) = delete;
};

#endif
