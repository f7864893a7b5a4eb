/**
 * @class vtkBEHARDIModel
 * @brief HARDI model: Q-ball (constant solid angle) ODF or constrained spherical deconvolution
 * FOD, with GFA, peaks and ISMI per voxel.
 *
 * Input 0: a DWI image ("DWI" point array with field data "BValues" and
 * "GradientDirections", as vtkBEDWIReader and vtkBEHARDIPhantom produce) or an SH image ("SH"
 * and "SHLmax", as vtkBESHImageReader produces; the fit is skipped). Input 1 (optional,
 * "Mask"): voxels where it is zero are skipped.
 *
 * Output: the input geometry with point arrays "SH" (ODF coefficients, MRtrix basis, world
 * frame), "GFA", "Peaks" (3 unit directions, world), "PeakValues", "PeakCount", "ISMI"
 * (0 isotropic, 1 single, 2 multiple fiber) and "ISMIIndex"; the input's other point arrays
 * except the DWI signal are passed. See be/HARDIModel.h for the formulas and the ISMI definition.
 *
 * Model CSD: constrained spherical deconvolution (Tournier 2007) of order CSDSHOrder; SH then
 * holds the FOD, Peaks its maxima, and GFA the GFA of the CSA ODF of the same signal. The
 * single-fiber response is estimated from the voxels with tensor FA >= ResponseFAThreshold (the
 * ResponseVoxels most anisotropic, as MRtrix dwi2response fa) unless Response holds one; the
 * response used is written to the field data array "Response".
 *
 * Multithreaded with vtkSMPTools; progress and abort are honoured between slices. Each rank
 * models the extent it is asked for.
 */
#ifndef vtkBEHARDIModel_h
#define vtkBEHARDIModel_h

#include "BundleExplorerFiltersModule.h"
#include "vtkImageAlgorithm.h"

class BUNDLEEXPLORERFILTERS_EXPORT vtkBEHARDIModel : public vtkImageAlgorithm
{
public:
  static vtkBEHARDIModel* New();
  vtkTypeMacro(vtkBEHARDIModel, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ModelTypes
  {
    CSA = 0,
    QBALL = 1,
    CSD = 2
  };
  /// CSA (default): constant-solid-angle Q-ball (Aganj 2010). QBALL: plain Q-ball (Descoteaux 2007).
  /// CSD: constrained spherical deconvolution (Tournier 2007).
  vtkSetClampMacro(Model, int, CSA, CSD);
  vtkGetMacro(Model, int);
  /// Even SH order 2..8. Default 6.
  vtkSetClampMacro(SHOrder, int, 2, 8);
  vtkGetMacro(SHOrder, int);
  /// Even SH order of the CSD FOD, 2..8. Default 8.
  vtkSetClampMacro(CSDSHOrder, int, 2, 8);
  vtkGetMacro(CSDSHOrder, int);
  /// CSD response: zonal SH coefficients (l = 0, 2, 4, 6, 8) of the b0-normalised single-fiber
  /// signal on the fitted shell. All zero (default): estimated from the data.
  void SetResponse(double r0, double r2, double r4, double r6, double r8);
  vtkGetVectorMacro(Response, double, 5);
  /// CSD response estimation: tensor FA threshold. Default 0.7.
  vtkSetClampMacro(ResponseFAThreshold, double, 0.05, 0.99);
  vtkGetMacro(ResponseFAThreshold, double);
  /// CSD response estimation: at most this many voxels (the most anisotropic). Default 300.
  vtkSetClampMacro(ResponseVoxels, int, 10, 1000000);
  vtkGetMacro(ResponseVoxels, int);
  /// Laplace-Beltrami regularisation. Default 0.006.
  vtkSetClampMacro(Lambda, double, 0.0, 10.0);
  vtkGetMacro(Lambda, double);
  /// Volumes with b <= this are b0. Default 50.
  vtkSetClampMacro(B0Threshold, double, 0.0, 1000.0);
  vtkGetMacro(B0Threshold, double);
  /// Peaks closer than this (degrees) are merged. Default 25.
  vtkSetClampMacro(MinSeparationAngle, double, 0.0, 90.0);
  vtkGetMacro(MinSeparationAngle, double);
  /// Peaks below this fraction of the largest are dropped. Default 0.5.
  vtkSetClampMacro(RelativePeakThreshold, double, 0.0, 1.0);
  vtkGetMacro(RelativePeakThreshold, double);
  /// At most this many peaks per voxel (1..3). Default 3.
  vtkSetClampMacro(MaxPeaks, int, 1, 3);
  vtkGetMacro(MaxPeaks, int);
  /// CSD: correct the directions of two or three peaks for the overlap of their lobes (a sum
  /// of single-fibre kernels fitted to the FOD, be/PeakFit.h). Default on.
  vtkSetMacro(PeakOverlapFit, bool);
  vtkGetMacro(PeakOverlapFit, bool);
  vtkBooleanMacro(PeakOverlapFit, bool);
  /// ISMI: GFA below this is isotropic. Default 0.35 (between the phantom's noise-only
  /// background and its fiber voxels at b=3000; lower it for b~1000 data).
  vtkSetClampMacro(ISMIGFAThreshold, double, 1e-6, 1.0);
  vtkGetMacro(ISMIGFAThreshold, double);
  /// ISMI: second/first peak ratio from which a voxel is multiple-fiber. Default 0.6.
  vtkSetClampMacro(ISMIMultipleRatio, double, 1e-6, 1.0);
  vtkGetMacro(ISMIMultipleRatio, double);
  /// Icosphere subdivisions of the peak search sphere. Default 4 (2562 vertices).
  vtkSetClampMacro(SphereSubdivisions, int, 2, 6);
  vtkGetMacro(SphereSubdivisions, int);

protected:
  vtkBEHARDIModel();
  ~vtkBEHARDIModel() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Model = CSA;
  int SHOrder = 6;
  int CSDSHOrder = 8;
  double Response[5] = { 0, 0, 0, 0, 0 };
  double ResponseFAThreshold = 0.7;
  int ResponseVoxels = 300;
  double Lambda = 0.006;
  double B0Threshold = 50.0;
  double MinSeparationAngle = 25.0;
  double RelativePeakThreshold = 0.5;
  int MaxPeaks = 3;
  bool PeakOverlapFit = true;
  double ISMIGFAThreshold = 0.35;
  double ISMIMultipleRatio = 0.6;
  int SphereSubdivisions = 4;

private:
  vtkBEHARDIModel(const vtkBEHARDIModel&) = delete;
  void operator=(const vtkBEHARDIModel&) = delete;
};

#endif
