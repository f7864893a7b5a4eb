/**
 * @class vtkBEDWIReader
 * @brief Diffusion-weighted NIfTI (.nii/.nii.gz, 4D) plus FSL bvals/bvecs.
 *
 * Output: vtkImageData in world space (see vtkBENIfTIReaderBase) with the point array "DWI"
 * (one component per volume, float32) and field data:
 *  - "BValues" (double, one per volume, s/mm^2)
 *  - "GradientDirections" (double, 3 components, one per volume): unit directions in world
 *    (RAS) space, converted from FSL's convention (voxel axes, x flipped when the affine's
 *    determinant is positive), as MRtrix does
 *  - "VoxelToRAS" (16 doubles)
 *
 * The gradient files are BValuesFile/BVectorsFile when set; otherwise they are looked up beside
 * the image as <stem>.bval/<stem>.bvec, <stem>.bvals/<stem>.bvecs, then bvals/bvecs.
 * A count that differs from the number of volumes is an error (empty output).
 */
#ifndef vtkBEDWIReader_h
#define vtkBEDWIReader_h

#include "vtkBENIfTIReaderBase.h"

#include <string>

class BUNDLEEXPLORERIO_EXPORT vtkBEDWIReader : public vtkBENIfTIReaderBase
{
public:
  static vtkBEDWIReader* New();
  vtkTypeMacro(vtkBEDWIReader, vtkBENIfTIReaderBase);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// FSL bvals file; empty (default) looks beside the image.
  vtkSetStringMacro(BValuesFile);
  vtkGetStringMacro(BValuesFile);
  /// FSL bvecs file; empty (default) looks beside the image.
  vtkSetStringMacro(BVectorsFile);
  vtkGetStringMacro(BVectorsFile);

  /// The gradient files actually used by the last read.
  const char* GetUsedBValuesFile() const { return this->UsedBVals.c_str(); }
  const char* GetUsedBVectorsFile() const { return this->UsedBVecs.c_str(); }

protected:
  vtkBEDWIReader();
  ~vtkBEDWIReader() override;

  const char* GetArrayName() const override { return "DWI"; }
  bool ProcessHeader() override;
  bool ProcessOutput(vtkImageData*) override;

  char* BValuesFile = nullptr;
  char* BVectorsFile = nullptr;

private:
  vtkBEDWIReader(const vtkBEDWIReader&) = delete;
  void operator=(const vtkBEDWIReader&) = delete;
  bool FindGradientFiles();
  std::string UsedBVals, UsedBVecs;
};

#endif
