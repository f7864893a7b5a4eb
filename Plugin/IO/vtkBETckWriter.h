/**
 * @class vtkBETckWriter
 * @brief Writes polylines as an MRtrix .tck file (Float32LE; arrays are not stored, .tck has none).
 */
#ifndef vtkBETckWriter_h
#define vtkBETckWriter_h

#include "vtkBETractogramWriterBase.h"

class BUNDLEEXPLORERIO_EXPORT vtkBETckWriter : public vtkBETractogramWriterBase
{
public:
  static vtkBETckWriter* New();
  vtkTypeMacro(vtkBETckWriter, vtkBETractogramWriterBase);

protected:
  vtkBETckWriter() = default;
  ~vtkBETckWriter() override = default;
  void WriteTractogram(const be::Tractogram& t) override;

private:
  vtkBETckWriter(const vtkBETckWriter&) = delete;
  void operator=(const vtkBETckWriter&) = delete;
};

#endif
