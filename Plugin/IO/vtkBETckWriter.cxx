#include "vtkBETckWriter.h"

#include "be/Tractogram.h"
#include "be/TractogramIO.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkBETckWriter);

//------------------------------------------------------------------------------
void vtkBETckWriter::WriteTractogram(const be::Tractogram& t)
{
  be::writeTck(this->FileName, t);
}
