#include "vtkBETrkWriter.h"

#include "be/Tractogram.h"
#include "be/TractogramIO.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkBETrkWriter);

//------------------------------------------------------------------------------
void vtkBETrkWriter::WriteTractogram(const be::Tractogram& t)
{
  be::writeTrk(this->FileName, t);
}
