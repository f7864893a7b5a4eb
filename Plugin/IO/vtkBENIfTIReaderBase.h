/**
 * @class vtkBENIfTIReaderBase
 * @brief Reads a NIfTI-1/2 volume (.nii, .nii.gz, 3D or 4D) into world space.
 *
 * The NIfTI part is VTK's vtkNIFTIImageReader; this class places the voxels in world (RAS mm)
 * space the way nibabel does: the sform when sform_code > 0, else the qform when
 * qform_code > 0, else nibabel's base affine (x flipped, centred). The output vtkImageData has
 * origin, spacing and direction matrix such that vtkImageData::TransformIndexToPhysicalPoint
 * gives the RAS position of each voxel centre. Intensities are scaled by scl_slope/scl_inter
 * and stored as float32 in one point array (all volumes as components) named by the subclass.
 *
 * Field data "VoxelToRAS" (16 doubles, row-major) holds the affine in the file's own index
 * order, for writers and for converting FSL gradient directions.
 *
 * The file is read completely on every rank; each rank outputs its requested sub-extent.
 */
#ifndef vtkBENIfTIReaderBase_h
#define vtkBENIfTIReaderBase_h

#include "BundleExplorerIOModule.h"
#include "vtkImageAlgorithm.h"

#include <array>
#include <string>

class vtkFloatArray;

class BUNDLEEXPLORERIO_EXPORT vtkBENIfTIReaderBase : public vtkImageAlgorithm
{
public:
  vtkTypeMacro(vtkBENIfTIReaderBase, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The NIfTI file (.nii or .nii.gz), or an MRtrix image (.mif, .mif.gz). Default: none.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  /// Whether a file has a NIfTI-1/NIfTI-2 header or is an MRtrix image (used by File > Open).
  virtual int CanReadFile(const char* fname);

  /// Number of volumes (4th dimension) found by the last RequestInformation.
  vtkGetMacro(NumberOfVolumes, int);

protected:
  vtkBENIfTIReaderBase();
  ~vtkBENIfTIReaderBase() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Name of the point array holding the volume data.
  virtual const char* GetArrayName() const = 0;
  /// Subclass hook after the header is read (e.g. find and check the gradient files).
  /// Return false after reporting an error with vtkErrorMacro.
  virtual bool ProcessHeader() { return true; }
  /// Subclass hook on the output (array already filled, full extent); may modify the array
  /// and add field data. Return false after vtkErrorMacro.
  virtual bool ProcessOutput(vtkImageData*) { return true; }

  char* FileName = nullptr;
  int NumberOfVolumes = 0;
  int Dimensions[3] = { 0, 0, 0 };
  /// Affine from NIfTI voxel index (i,j,k as stored in the file) to RAS mm, row-major.
  std::array<double, 16> VoxelToRAS{};
  /// Whether the NIfTI reader reversed the slice order (qfac = -1).
  bool SlicesReversed = false;
  std::string HeaderError;

private:
  vtkBENIfTIReaderBase(const vtkBENIfTIReaderBase&) = delete;
  void operator=(const vtkBENIfTIReaderBase&) = delete;
  bool ReadHeader();
  bool ReadMifHeader();
  bool SplitAffine(const double a[3][4]);
  int FinishOutput(vtkFloatArray* data, vtkInformation* outInfo, vtkImageData* output);
  double Origin[3] = { 0, 0, 0 };
  double Spacing[3] = { 1, 1, 1 };
  double Direction[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
};

#endif
