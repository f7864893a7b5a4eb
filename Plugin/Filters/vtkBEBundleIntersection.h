/**
 * @class vtkBEBundleIntersection
 * @brief Overlap of a hull with a second bundle (paper §4.2.1), for intersection marking.
 *
 * Input 0: a closed hull surface (vtkBEFiberHull output, or any closed polydata). Input 1
 * ("Bundle"): the second bundle, either fibers (line cells; made solid as their hull volume
 * with FiberRadius, ClosingSteps, DilationSteps) or a closed surface. Both are rasterized on
 * one sparse grid of VoxelSize (0 = automatic, hull extent / 100).
 *
 * Output 0: the hull with point array "Overlap": the distance (mm) along the hull's surface to
 * the boundary of the part inside the other bundle, negative inside it (a shader draws
 * Overlap < 0 transparent and |Overlap| < width as the outline); field array "OverlapVolume"
 * (mm^3). Output 1: vtkImageData "OverlapMask" (unsigned char, 1 inside both bundles) over the
 * hull's bounding box plus a voxel, for a 3D-texture route.
 *
 * Both inputs are requested whole; piece 0 produces the outputs.
 */
#ifndef vtkBEBundleIntersection_h
#define vtkBEBundleIntersection_h

#include "BundleExplorerFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class vtkImageData;

class BUNDLEEXPLORERFILTERS_EXPORT vtkBEBundleIntersection : public vtkPolyDataAlgorithm
{
public:
  static vtkBEBundleIntersection* New();
  vtkTypeMacro(vtkBEBundleIntersection, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The second bundle (input port 1).
  void SetBundleConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  /// The overlap mask (output port 1).
  vtkImageData* GetMaskOutput();

  /// Voxel edge of the common grid (mm); 0 = automatic. Default 0.
  vtkSetMacro(VoxelSize, double);
  vtkGetMacro(VoxelSize, double);
  ///@{
  /// How fibers on the Bundle port become a solid (see vtkBEFiberHull; same defaults).
  vtkSetMacro(FiberRadius, double);
  vtkGetMacro(FiberRadius, double);
  vtkSetMacro(ClosingSteps, int);
  vtkGetMacro(ClosingSteps, int);
  vtkSetMacro(DilationSteps, int);
  vtkGetMacro(DilationSteps, int);
  ///@}
  /// Overlap volume of the last run (mm^3).
  vtkGetMacro(OverlapVolume, double);

protected:
  vtkBEBundleIntersection();
  ~vtkBEBundleIntersection() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double VoxelSize = 0.0;
  double FiberRadius = 0.0;
  int ClosingSteps = 2;
  int DilationSteps = 0;
  double OverlapVolume = 0.0;

private:
  vtkBEBundleIntersection(const vtkBEBundleIntersection&) = delete;
  void operator=(const vtkBEBundleIntersection&) = delete;
};

#endif
