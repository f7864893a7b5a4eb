#include "vtkBETractogramWriterBase.h"

#include "vtkBETractogramConversion.h"

#include "be/Tractogram.h"

#include "vtkInformation.h"
#include "vtkPolyData.h"

//------------------------------------------------------------------------------
vtkBETractogramWriterBase::vtkBETractogramWriterBase() = default;

//------------------------------------------------------------------------------
vtkBETractogramWriterBase::~vtkBETractogramWriterBase()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
int vtkBETractogramWriterBase::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

//------------------------------------------------------------------------------
void vtkBETractogramWriterBase::WriteData()
{
  vtkPolyData* input = vtkPolyData::SafeDownCast(this->GetInput());
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro(<< "no file name set");
    return;
  }
  if (!input)
  {
    vtkErrorMacro(<< this->FileName << ": input is not polygonal data");
    return;
  }
  try
  {
    const be::Tractogram t = vtkBETractogramConversion::FromPolyData(input);
    if (t.numStreamlines() == 0 && input->GetNumberOfCells() > 0)
    {
      vtkWarningMacro(<< this->FileName << ": input has no polylines; writing an empty tractogram");
    }
    this->WriteTractogram(t);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
  }
}

//------------------------------------------------------------------------------
void vtkBETractogramWriterBase::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
