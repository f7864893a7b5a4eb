/**
 * @class vtkBEFiberHull
 * @brief Closed surface around a fiber bundle (be::computeFiberHull, OpenVDB).
 *
 * The paper's hull (§3.3): the fibers are rasterized as tubes of FiberRadius on a sparse grid
 * of VoxelSize, closed by ClosingSteps and dilated by DilationSteps voxels, the surface is
 * extracted (OpenVDB's dual mesher, checked closed, manifold and free of self-intersections,
 * marching tetrahedra as the fallback) and smoothed for
 * SmoothingIterations passes of SmoothingStrength; with KeepOutsideFibers no vertex enters
 * the rasterized fiber volume while it is smoothed.
 *
 * Input: any point set with line or polyline cells (tracking output, a tractogram reader,
 * Extract Selection or Threshold of those). With a numeric cell array named BundleArrayName
 * (default "Bundle") each bundle gets its own hull.
 *
 * Output: one closed, outward-oriented triangle surface per bundle and connected component,
 * in world coordinates, with point "Normals" and cell arrays "Bundle" and "HullId"; field
 * arrays "HullVolume", "RasterizedFiberVolume" (mm^3), "VoxelSize", "FiberRadius" (mm).
 *
 * The hull needs every fiber: each rank requests the whole input, and only piece 0 produces
 * the surface (the other pieces are empty).
 */
#ifndef vtkBEFiberHull_h
#define vtkBEFiberHull_h

#include "BundleExplorerFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class BUNDLEEXPLORERFILTERS_EXPORT vtkBEFiberHull : public vtkPolyDataAlgorithm
{
public:
  static vtkBEFiberHull* New();
  vtkTypeMacro(vtkBEFiberHull, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Voxel edge (mm); 0 = automatic (longest side of the fibers' bounding box / 100, or 1 mm).
  /// Default 0.
  vtkSetMacro(VoxelSize, double);
  vtkGetMacro(VoxelSize, double);
  /// Rasterization radius of each fiber (mm); 0 = one voxel. Default 0.
  vtkSetMacro(FiberRadius, double);
  vtkGetMacro(FiberRadius, double);
  /// Closing radius (voxels) that fills the gaps between fibers. Default 2.
  vtkSetMacro(ClosingSteps, int);
  vtkGetMacro(ClosingSteps, int);
  /// Extra dilation (voxels). Default 0.
  vtkSetMacro(DilationSteps, int);
  vtkGetMacro(DilationSteps, int);
  /// Surface smoothing passes. Default 20.
  vtkSetMacro(SmoothingIterations, int);
  vtkGetMacro(SmoothingIterations, int);
  /// Fraction of the way to the neighbours' centroid per pass, (0, 1]. Default 0.5.
  vtkSetMacro(SmoothingStrength, double);
  vtkGetMacro(SmoothingStrength, double);
  enum SmoothingMethods
  {
    TAUBIN = 0,
    LAPLACIAN = 1
  };
  /// TAUBIN (default; does not shrink) or LAPLACIAN (shrinks).
  vtkSetClampMacro(SmoothingMethod, int, TAUBIN, LAPLACIAN);
  vtkGetMacro(SmoothingMethod, int);
  /// Keep the smoothed surface out of the rasterized fiber volume. Default on.
  vtkSetMacro(KeepOutsideFibers, bool);
  vtkGetMacro(KeepOutsideFibers, bool);
  vtkBooleanMacro(KeepOutsideFibers, bool);
  /// Drop the surfaces of voids inside a hull. Default on.
  vtkSetMacro(FillCavities, bool);
  vtkGetMacro(FillCavities, bool);
  vtkBooleanMacro(FillCavities, bool);
  /// Cell array grouping fibers into bundles (one hull each); empty = all fibers together.
  /// Default "Bundle".
  vtkSetStringMacro(BundleArrayName);
  vtkGetStringMacro(BundleArrayName);

protected:
  vtkBEFiberHull();
  ~vtkBEFiberHull() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double VoxelSize = 0.0;
  double FiberRadius = 0.0;
  int ClosingSteps = 2;
  int DilationSteps = 0;
  int SmoothingIterations = 20;
  double SmoothingStrength = 0.5;
  int SmoothingMethod = TAUBIN;
  bool KeepOutsideFibers = true;
  bool FillCavities = true;
  char* BundleArrayName = nullptr;

private:
  vtkBEFiberHull(const vtkBEFiberHull&) = delete;
  void operator=(const vtkBEFiberHull&) = delete;
};

#endif
