/**
 * @class vtkBESHImageReader
 * @brief Spherical-harmonic (ODF/FOD) NIfTI volumes: MRtrix dwi2fod output or DIPY coefficients.
 *
 * The 4th dimension holds the even-order SH coefficients; lmax follows from their count
 * ((l+1)(l+2)/2). Output: vtkImageData in world space (see vtkBENIfTIReaderBase) with the point
 * array "SH" always in the MRtrix3 basis and the world (RAS) frame, so downstream filters see
 * one convention; field data "SHLmax" and "SHBasis" ("MRtrix").
 *
 * Basis (input convention):
 *  - MRtrix (default): MRtrix3 basis, directions in scanner (world) space, as dwi2fod writes.
 *  - Descoteaux07: DIPY's descoteaux07 basis (DIPY 1.6 default, legacy form) with directions
 *    in the frame of the FSL bvecs DIPY was fitted with; converted to world as MRtrix converts
 *    FSL gradients (voxel axes, x flipped when the affine's determinant is positive).
 */
#ifndef vtkBESHImageReader_h
#define vtkBESHImageReader_h

#include "vtkBENIfTIReaderBase.h"

class BUNDLEEXPLORERIO_EXPORT vtkBESHImageReader : public vtkBENIfTIReaderBase
{
public:
  static vtkBESHImageReader* New();
  vtkTypeMacro(vtkBESHImageReader, vtkBENIfTIReaderBase);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum BasisType
  {
    MRTRIX = 0,
    DESCOTEAUX07 = 1
  };
  /// Convention of the file's coefficients. Default MRTRIX.
  vtkSetClampMacro(Basis, int, MRTRIX, DESCOTEAUX07);
  vtkGetMacro(Basis, int);

  /// lmax found from the coefficient count by the last RequestInformation (-1 if invalid).
  vtkGetMacro(Lmax, int);

protected:
  vtkBESHImageReader();
  ~vtkBESHImageReader() override;

  const char* GetArrayName() const override { return "SH"; }
  bool ProcessHeader() override;
  bool ProcessOutput(vtkImageData*) override;

  int Basis = MRTRIX;
  int Lmax = -1;

private:
  vtkBESHImageReader(const vtkBESHImageReader&) = delete;
  void operator=(const vtkBESHImageReader&) = delete;
};

#endif
