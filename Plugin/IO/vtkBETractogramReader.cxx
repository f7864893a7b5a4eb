#include "vtkBETractogramReader.h"

#include "be/TractogramIO.h"
#include "vtkBETractogramConversion.h"

#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cctype>
#include <string>

vtkStandardNewMacro(vtkBETractogramReader);

//------------------------------------------------------------------------------
vtkBETractogramReader::vtkBETractogramReader()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
vtkBETractogramReader::~vtkBETractogramReader()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
int vtkBETractogramReader::CanReadFile(const char* fname)
{
  if (!fname)
  {
    return 0;
  }
  std::string f(fname);
  std::transform(f.begin(), f.end(), f.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* e : { ".trk", ".tck", ".trx" })
  {
    if (f.size() > 4 && f.compare(f.size() - 4, 4, e) == 0)
    {
      return 1;
    }
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkBETractogramReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  outputVector->GetInformationObject(0)->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkBETractogramReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  output->Initialize();
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro(<< "no file name set");
    return 0;
  }
  be::TractogramReadOptions opt;
  opt.minPoints = this->MinimumNumberOfPoints;
  be::ReadReport report;
  be::Tractogram t;
  try
  {
    t = be::readTractogram(this->FileName, opt, &report);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  this->UpdateProgress(0.7);
  if (report.droppedEmpty || report.droppedShort || report.droppedNonFinite)
  {
    vtkWarningMacro(<< this->FileName << ": skipped " << report.droppedEmpty
                    << " empty streamlines, " << report.droppedShort << " with fewer than "
                    << this->MinimumNumberOfPoints << " points and " << report.droppedNonFinite
                    << " with NaN/Inf coordinates");
  }
  if (!report.notes.empty())
  {
    vtkWarningMacro(<< this->FileName << ": " << report.notes);
  }

  const int piece = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  const int npieces =
    std::max(1, outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()));
  const size_t n = t.numStreamlines();
  const size_t first = n * static_cast<size_t>(piece) / static_cast<size_t>(npieces);
  const size_t last = n * static_cast<size_t>(piece + 1) / static_cast<size_t>(npieces);
  vtkBETractogramConversion::ToPolyData(t, first, last, output);
  return 1;
}

//------------------------------------------------------------------------------
void vtkBETractogramReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "MinimumNumberOfPoints: " << this->MinimumNumberOfPoints << "\n";
}
