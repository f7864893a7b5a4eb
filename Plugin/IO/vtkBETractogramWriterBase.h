/**
 * @class vtkBETractogramWriterBase
 * @brief Shared part of the .tck and .trk writers: polylines of a vtkPolyData to a file.
 *
 * Vertices and polygons are ignored. Errors (no polylines, unwritable file) are reported with
 * vtkErrorMacro naming the file. For distributed data ParaView gathers the pieces first
 * (vtkParallelSerialWriter in the XML).
 */
#ifndef vtkBETractogramWriterBase_h
#define vtkBETractogramWriterBase_h

#include "BundleExplorerIOModule.h"
#include "vtkWriter.h"

namespace be
{
struct Tractogram;
}

class BUNDLEEXPLORERIO_EXPORT vtkBETractogramWriterBase : public vtkWriter
{
public:
  vtkTypeMacro(vtkBETractogramWriterBase, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Output file name. Default: none.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

protected:
  vtkBETractogramWriterBase();
  ~vtkBETractogramWriterBase() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;
  /// Writes t to this->FileName; throws on failure.
  virtual void WriteTractogram(const be::Tractogram& t) = 0;

  char* FileName = nullptr;

private:
  vtkBETractogramWriterBase(const vtkBETractogramWriterBase&) = delete;
  void operator=(const vtkBETractogramWriterBase&) = delete;
};

#endif
