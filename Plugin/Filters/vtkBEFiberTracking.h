/**
 * @class vtkBEFiberTracking
 * @brief Deterministic HARDI tractography along per-voxel peak directions (be::Tracker).
 *
 * Input 0: image with a "Peaks" point array (9 components: up to three world-space unit
 * directions, as vtkBEHARDIModel writes) and optionally "PeakCount", "PeakValues", "GFA",
 * "ISMI". Input 1 (optional, "Seeds"): a seed mask image (nonzero voxels are seeded,
 * SeedsPerVoxel each) or any point set (its points are the seeds). Input 2 (optional,
 * "Mask"): tracking mask on the same grid as input 0.
 *
 * Output: polylines with point arrays "Tangent", "GFA", "ISMI", "WMDistance" (mm to the
 * white-matter boundary, > 0 inside) and cell arrays "Length" (mm), "SeedId", "StopReason"
 * (2 components: first point's end, last point's end; see be::StopReason).
 *
 * The result depends only on the seeds and parameters: not on the thread count (vtkSMPTools)
 * nor on the number of ranks (each rank tracks a contiguous share of the seed list on the
 * whole peak field, which every rank requests).
 */
#ifndef vtkBEFiberTracking_h
#define vtkBEFiberTracking_h

#include "BundleExplorerFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class BUNDLEEXPLORERFILTERS_EXPORT vtkBEFiberTracking : public vtkPolyDataAlgorithm
{
public:
  static vtkBEFiberTracking* New();
  vtkTypeMacro(vtkBEFiberTracking, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SeedTypes
  {
    SPHERE = 0,
    BOX = 1,
    SEED_INPUT = 2
  };
  /// Where seeds come from. Default SPHERE.
  vtkSetClampMacro(SeedType, int, SPHERE, SEED_INPUT);
  vtkGetMacro(SeedType, int);
  /// Seed sphere centre (world mm). Default (0,0,0).
  vtkSetVector3Macro(SeedCenter, double);
  vtkGetVector3Macro(SeedCenter, double);
  /// Seed sphere radius (mm). Default 5.
  vtkSetClampMacro(SeedRadius, double, 0.0, 1e6);
  vtkGetMacro(SeedRadius, double);
  /// Seed box (xmin, xmax, ymin, ymax, zmin, zmax; world mm). Default -5..5.
  vtkSetVector6Macro(SeedBox, double);
  vtkGetVector6Macro(SeedBox, double);
  /// Seeds per voxel of the seed region, jittered. Default 1.
  vtkSetClampMacro(SeedsPerVoxel, int, 1, 1000);
  vtkGetMacro(SeedsPerVoxel, int);
  /// Jitter seed. Default 0.
  vtkSetMacro(RandomSeed, int);
  vtkGetMacro(RandomSeed, int);

  /// Step (mm). Default 0.5.
  vtkSetMacro(StepSize, double);
  vtkGetMacro(StepSize, double);
  /// 0 = RK2 (default), 1 = RK4.
  vtkSetClampMacro(Integrator, int, 0, 1);
  vtkGetMacro(Integrator, int);
  /// 0 = trilinear (default), 1 = nearest voxel.
  vtkSetClampMacro(Interpolation, int, 0, 1);
  vtkGetMacro(Interpolation, int);
  /// Largest direction change per step (degrees). Default 45.
  vtkSetMacro(MaxAngle, double);
  vtkGetMacro(MaxAngle, double);
  /// A voxel peak farther than this from the incoming direction is not followed. Default 15:
  /// wider cones let fibers slide into a crossing bundle at 45-degree crossings.
  vtkSetMacro(PeakAngle, double);
  vtkGetMacro(PeakAngle, double);
  /// Where no neighbouring peak lies within PeakAngle, accept peaks up to MaxAngle. Default on.
  vtkSetMacro(PeakAngleFallback, bool);
  vtkGetMacro(PeakAngleFallback, bool);
  vtkBooleanMacro(PeakAngleFallback, bool);
  /// mm: peaks are chosen against the fiber's direction over this much of its path (the chord);
  /// negative (default -1): one voxel; 0: the last step (be::TrackingParams::referenceLength).
  vtkSetMacro(ReferenceLength, double);
  vtkGetMacro(ReferenceLength, double);
  /// Fibers shorter than this (mm) are dropped. Default 10.
  vtkSetMacro(MinLength, double);
  vtkGetMacro(MinLength, double);
  /// Length cap (mm). Default 300.
  vtkSetMacro(MaxLength, double);
  vtkGetMacro(MaxLength, double);
  /// Stop where GFA falls below this. Default 0.1.
  vtkSetMacro(GFAThreshold, double);
  vtkGetMacro(GFAThreshold, double);
  /// Use the ISMI class (stop in isotropic voxels, main peak in single-fiber voxels). Default on.
  vtkSetMacro(UseISMI, bool);
  vtkGetMacro(UseISMI, bool);
  vtkBooleanMacro(UseISMI, bool);
  /// Track both ways from each seed. Default on.
  vtkSetMacro(Bidirectional, bool);
  vtkGetMacro(Bidirectional, bool);
  vtkBooleanMacro(Bidirectional, bool);
  /// Name of the 9-component peak array. Default "Peaks".
  vtkSetStringMacro(PeaksArrayName);
  vtkGetStringMacro(PeaksArrayName);

  /// Seeds and fibers of the last run on this rank.
  vtkGetMacro(NumberOfSeeds, vtkIdType);

protected:
  vtkBEFiberTracking();
  ~vtkBEFiberTracking() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int SeedType = SPHERE;
  double SeedCenter[3] = { 0, 0, 0 };
  double SeedRadius = 5.0;
  double SeedBox[6] = { -5, 5, -5, 5, -5, 5 };
  int SeedsPerVoxel = 1;
  int RandomSeed = 0;
  double StepSize = 0.5;
  int Integrator = 0;
  int Interpolation = 0;
  double MaxAngle = 45.0;
  double PeakAngle = 15.0;
  bool PeakAngleFallback = true;
  double ReferenceLength = -1.0;
  double MinLength = 10.0;
  double MaxLength = 300.0;
  double GFAThreshold = 0.1;
  bool UseISMI = true;
  bool Bidirectional = true;
  char* PeaksArrayName = nullptr;
  vtkIdType NumberOfSeeds = 0;

private:
  vtkBEFiberTracking(const vtkBEFiberTracking&) = delete;
  void operator=(const vtkBEFiberTracking&) = delete;
};

#endif
