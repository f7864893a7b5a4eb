/**
 * @class vtkBETrkWriter
 * @brief Writes polylines as a TrackVis .trk v2 file: 1-component point arrays become scalars, cell arrays properties (10 each at most); the volume reference comes from the field data a .trk/.trx reader left, else 1 mm identity covering the bounds.
 */
#ifndef vtkBETrkWriter_h
#define vtkBETrkWriter_h

#include "vtkBETractogramWriterBase.h"

class BUNDLEEXPLORERIO_EXPORT vtkBETrkWriter : public vtkBETractogramWriterBase
{
public:
  static vtkBETrkWriter* New();
  vtkTypeMacro(vtkBETrkWriter, vtkBETractogramWriterBase);

protected:
  vtkBETrkWriter() = default;
  ~vtkBETrkWriter() override = default;
  void WriteTractogram(const be::Tractogram& t) override;

private:
  vtkBETrkWriter(const vtkBETrkWriter&) = delete;
  void operator=(const vtkBETrkWriter&) = delete;
};

#endif
