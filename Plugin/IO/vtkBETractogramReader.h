/**
 * @class vtkBETractogramReader
 * @brief Reads TrackVis .trk, MRtrix .tck and TRX .trx tractograms into vtkPolyData polylines.
 *
 * Points are world RAS mm, so fibers overlay a vtkBEDWIReader image of the same subject exactly.
 * .trk per-point scalars and per-track properties, and .trx dpv/dps arrays, become point and
 * cell arrays. The .trk/.trx volume reference is kept as field data ("VoxelToRAS",
 * "ReferenceDimensions", "ReferenceVoxelSize") so that a .trk written back keeps it.
 *
 * In a distributed run each rank outputs a contiguous share of the streamlines.
 * Bad input: a vtkErrorMacro naming the file and the problem, and an empty output.
 */
#ifndef vtkBETractogramReader_h
#define vtkBETractogramReader_h

#include "BundleExplorerIOModule.h"
#include "vtkPolyDataAlgorithm.h"

class BUNDLEEXPLORERIO_EXPORT vtkBETractogramReader : public vtkPolyDataAlgorithm
{
public:
  static vtkBETractogramReader* New();
  vtkTypeMacro(vtkBETractogramReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The tractogram file (.trk, .tck or .trx). Default: none.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  /// Streamlines with fewer points are skipped (with a warning). Default 2: one-point
  /// streamlines carry no direction.
  vtkSetClampMacro(MinimumNumberOfPoints, int, 1, 1000000);
  vtkGetMacro(MinimumNumberOfPoints, int);

  /// Whether the extension is one this reader handles.
  virtual int CanReadFile(const char* fname);

protected:
  vtkBETractogramReader();
  ~vtkBETractogramReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  int MinimumNumberOfPoints = 2;

private:
  vtkBETractogramReader(const vtkBETractogramReader&) = delete;
  void operator=(const vtkBETractogramReader&) = delete;
};

#endif
