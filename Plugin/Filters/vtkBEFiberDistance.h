/**
 * @class vtkBEFiberDistance
 * @brief Per fiber point, the signed distance (mm, negative inside) to a surface.
 *
 * Distance coloring (paper §3.4). Input 0: fibers (any point set; every point gets a value).
 * Input 1 (optional, "Surface"): a closed triangle surface — another bundle's hull, a
 * segmentation, a ParaView Sphere. Without it the distance is to the fibers' own hull,
 * computed with the hull properties below (as vtkBEFiberHull; with a BundleArrayName array,
 * each fiber to its own bundle's hull).
 *
 * Output: the input with point array "HullDistance" (float, mm). Exact point-triangle
 * distances (a BVH, within 0.02 mm), as exact far from the surface as near it. A surface that
 * is not closed gives unsigned distances and a warning; inconsistently oriented closed
 * surfaces are reoriented.
 *
 * The surface and, for the default hull, the fibers are requested whole on every rank; each
 * rank measures its own piece of the fibers.
 */
#ifndef vtkBEFiberDistance_h
#define vtkBEFiberDistance_h

#include "BundleExplorerFiltersModule.h"
#include "vtkPointSetAlgorithm.h"

class BUNDLEEXPLORERFILTERS_EXPORT vtkBEFiberDistance : public vtkPointSetAlgorithm
{
public:
  static vtkBEFiberDistance* New();
  vtkTypeMacro(vtkBEFiberDistance, vtkPointSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The surface (input port 1).
  void SetSurfaceConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

  /// Name of the output point array. Default "HullDistance".
  vtkSetStringMacro(ResultArrayName);
  vtkGetStringMacro(ResultArrayName);

  ///@{
  /// Hull parameters for the default surface (see vtkBEFiberHull; same defaults).
  vtkSetMacro(VoxelSize, double);
  vtkGetMacro(VoxelSize, double);
  vtkSetMacro(FiberRadius, double);
  vtkGetMacro(FiberRadius, double);
  vtkSetMacro(ClosingSteps, int);
  vtkGetMacro(ClosingSteps, int);
  vtkSetMacro(DilationSteps, int);
  vtkGetMacro(DilationSteps, int);
  vtkSetMacro(SmoothingIterations, int);
  vtkGetMacro(SmoothingIterations, int);
  vtkSetMacro(SmoothingStrength, double);
  vtkGetMacro(SmoothingStrength, double);
  vtkSetMacro(KeepOutsideFibers, bool);
  vtkGetMacro(KeepOutsideFibers, bool);
  vtkBooleanMacro(KeepOutsideFibers, bool);
  vtkSetStringMacro(BundleArrayName);
  vtkGetStringMacro(BundleArrayName);
  ///@}

  /// Whether the last run produced signed distances.
  vtkGetMacro(Signed, bool);

protected:
  vtkBEFiberDistance();
  ~vtkBEFiberDistance() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int ComputeInputUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* ResultArrayName = nullptr;
  double VoxelSize = 0.0;
  double FiberRadius = 0.0;
  int ClosingSteps = 2;
  int DilationSteps = 0;
  int SmoothingIterations = 20;
  double SmoothingStrength = 0.5;
  bool KeepOutsideFibers = true;
  char* BundleArrayName = nullptr;
  bool Signed = true;

private:
  vtkBEFiberDistance(const vtkBEFiberDistance&) = delete;
  void operator=(const vtkBEFiberDistance&) = delete;
};

#endif
