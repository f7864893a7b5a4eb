/**
 * @class vtkBEHARDIPhantom
 * @brief The built-in default data: a multi-tensor HARDI phantom with ground truth.
 *
 * Output vtkImageData (RAS mm, centred on the origin) with the same arrays as vtkBEDWIReader
 * ("DWI" point array, "BValues"/"GradientDirections"/"VoxelToRAS" field data), plus ground
 * truth point arrays: "BundleMask" (bit b set where bundle b is), "FiberCount",
 * "TrueDirections" (3 x 3 components: bundle 0, 1, 2; zero where absent) and "Fractions".
 * Output port 1: ground-truth fibers (polylines along each bundle, cell array "Bundle"),
 * NumberOfFibers per bundle, for trying the fiber filters and representations without tracking.
 * The signal is seeded: the same parameters give the same bytes.
 */
#ifndef vtkBEHARDIPhantom_h
#define vtkBEHARDIPhantom_h

#include "BundleExplorerIOModule.h"
#include "vtkImageAlgorithm.h"

class BUNDLEEXPLORERIO_EXPORT vtkBEHARDIPhantom : public vtkImageAlgorithm
{
public:
  static vtkBEHARDIPhantom* New();
  vtkTypeMacro(vtkBEHARDIPhantom, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ConfigurationType
  {
    CROSSING = 0,
    KISSING = 1,
    FANNING = 2,
    THREE_WAY_CROSSING = 3
  };
  /// Bundle layout. Default CROSSING.
  vtkSetClampMacro(Configuration, int, CROSSING, THREE_WAY_CROSSING);
  vtkGetMacro(Configuration, int);
  /// Volume size in voxels. Default 40 x 40 x 20.
  vtkSetVector3Macro(Dimensions, int);
  vtkGetVector3Macro(Dimensions, int);
  /// Isotropic voxel size in mm. Default 2.
  vtkSetClampMacro(VoxelSize, double, 0.1, 20.0);
  vtkGetMacro(VoxelSize, double);
  /// Angle between bundle 0 and bundle 1 in degrees. Default 90.
  vtkSetClampMacro(CrossingAngle, double, 0.0, 90.0);
  vtkGetMacro(CrossingAngle, double);
  /// Bundle radius in mm. Default 10.
  vtkSetClampMacro(BundleRadius, double, 0.5, 500.0);
  vtkGetMacro(BundleRadius, double);
  /// Diffusion weighting in s/mm^2. Default 3000.
  vtkSetClampMacro(BValue, double, 100.0, 30000.0);
  vtkGetMacro(BValue, double);
  /// Number of diffusion-weighted directions. Default 60.
  vtkSetClampMacro(NumberOfDirections, int, 6, 512);
  vtkGetMacro(NumberOfDirections, int);
  /// Number of b=0 volumes (first). Default 1.
  vtkSetClampMacro(NumberOfB0, int, 0, 64);
  vtkGetMacro(NumberOfB0, int);
  /// S0/sigma of the Rician noise; 0 turns noise off. Default 25.
  vtkSetClampMacro(SNR, double, 0.0, 1e6);
  vtkGetMacro(SNR, double);
  /// Ground-truth fibers per bundle on output port 1. Default 200.
  vtkSetClampMacro(NumberOfFibers, int, 1, 100000);
  vtkGetMacro(NumberOfFibers, int);
  /// Noise seed. Default 1.
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);

protected:
  vtkBEHARDIPhantom();
  ~vtkBEHARDIPhantom() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;

  int Configuration = CROSSING;
  int Dimensions[3] = { 40, 40, 20 };
  double VoxelSize = 2.0;
  double CrossingAngle = 90.0;
  double BundleRadius = 10.0;
  double BValue = 3000.0;
  int NumberOfDirections = 60;
  int NumberOfB0 = 1;
  double SNR = 25.0;
  int Seed = 1;
  int NumberOfFibers = 200;

private:
  vtkBEHARDIPhantom(const vtkBEHARDIPhantom&) = delete;
  void operator=(const vtkBEHARDIPhantom&) = delete;
};

#endif
