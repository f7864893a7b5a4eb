#include "vtkBENIfTIReaderBase.h"
#include "vtkBEImagePiece.h"

#include "be/Error.h"
#include "be/MifFormat.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix4x4.h"
#include "vtkNIFTIImageHeader.h"
#include "vtkNIFTIImageReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTemplateAliasMacro.h"

#include <cmath>
#include <cstdint>
#include <zlib.h>
#include <limits>
#include <sys/stat.h>

namespace
{
// Collects the messages vtkNIFTIImageReader reports so ours can name the file and the cause.
struct ErrorCatcher
{
  std::string Message;
  vtkNew<vtkCallbackCommand> Cb;
  explicit ErrorCatcher(vtkObject* obj)
  {
    this->Cb->SetClientData(this);
    this->Cb->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
      auto* self = static_cast<ErrorCatcher*>(cd);
      if (data && self->Message.empty())
      {
        self->Message = static_cast<const char*>(data);
      }
    });
    obj->AddObserver(vtkCommand::ErrorEvent, this->Cb);
    obj->AddObserver(vtkCommand::WarningEvent, this->Cb);
  }
};

template <typename T>
vtkIdType ScaleToFloat(const T* in, vtkIdType n, double slope, double inter, float* out)
{
  vtkIdType bad = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double v = static_cast<double>(in[i]) * slope + inter;
    if (!std::isfinite(v))
    {
      ++bad;
      v = 0;
    }
    out[i] = static_cast<float>(v);
  }
  return bad;
}

bool IsMif(const char* name)
{
  const std::string f = name ? name : "";
  auto ends = [&](const char* e) {
    const size_t n = std::char_traits<char>::length(e);
    return f.size() >= n && f.compare(f.size() - n, n, e) == 0;
  };
  return ends(".mif") || ends(".mif.gz");
}

std::string Trim(std::string s)
{
  while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
  {
    s.pop_back();
  }
  const auto p = s.rfind(": ");
  return p == std::string::npos ? s : s.substr(p + 2);
}
}

//------------------------------------------------------------------------------
vtkBENIfTIReaderBase::vtkBENIfTIReaderBase()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
vtkBENIfTIReaderBase::~vtkBENIfTIReaderBase()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
int vtkBENIfTIReaderBase::CanReadFile(const char* fname)
{
  if (fname && IsMif(fname))
  {
    try
    {
      be::readMifHeader(fname);
      return 1;
    }
    catch (const std::exception&)
    {
      return 0;
    }
  }
  vtkNew<vtkNIFTIImageReader> r;
  return fname && r->CanReadFile(fname) ? 1 : 0;
}

//------------------------------------------------------------------------------
bool vtkBENIfTIReaderBase::ReadHeader()
{
  this->HeaderError.clear();
  this->NumberOfVolumes = 0;
  if (!this->FileName || !*this->FileName)
  {
    this->HeaderError = "no file name set";
    return false;
  }
  struct stat st;
  if (stat(this->FileName, &st) != 0)
  {
    this->HeaderError = std::string(this->FileName) + ": file does not exist";
    return false;
  }
  if (!S_ISREG(st.st_mode))
  {
    this->HeaderError = std::string(this->FileName) + ": not a regular file (a directory?)";
    return false;
  }

  if (IsMif(this->FileName))
  {
    return this->ReadMifHeader();
  }

  vtkNew<vtkNIFTIImageReader> reader;
  ErrorCatcher catcher(reader);
  if (!reader->CanReadFile(this->FileName))
  {
    this->HeaderError = std::string(this->FileName) + ": not a NIfTI-1/NIfTI-2 file (bad header)";
    return false;
  }
  reader->SetFileName(this->FileName);
  reader->TimeAsVectorOn();
  reader->UpdateInformation();
  if (!catcher.Message.empty() || reader->GetErrorCode() != 0)
  {
    this->HeaderError =
      std::string(this->FileName) + ": " + (catcher.Message.empty() ? "unreadable header" : Trim(catcher.Message));
    return false;
  }
  vtkNIFTIImageHeader* hdr = reader->GetNIFTIHeader();
  // vtkNIFTIImageReader falls back to Analyze 7.5 when the magic is wrong; nibabel refuses.
  const std::string magic = hdr->GetMagic() ? hdr->GetMagic() : "";
  if (magic != "n+1" && magic != "ni1" && magic != "n+2" && magic != "ni2")
  {
    this->HeaderError = std::string(this->FileName) + ": not a NIfTI-1/NIfTI-2 file (bad magic)";
    return false;
  }
  // VTK does not check sizeof_hdr; nibabel warns and MRtrix refuses a wrong one.
  {
    gzFile gz = gzopen(this->FileName, "rb");
    int32_t sizeofHdr = 0;
    const int got = gz ? gzread(gz, &sizeofHdr, 4) : 0;
    if (gz)
    {
      gzclose(gz);
    }
    const uint32_t u = static_cast<uint32_t>(sizeofHdr);
    const uint32_t swapped = (u >> 24) | ((u >> 8) & 0xff00u) | ((u << 8) & 0xff0000u) | (u << 24);
    if (got != 4 || !(u == 348 || u == 540 || swapped == 348 || swapped == 540))
    {
      this->HeaderError = std::string(this->FileName) + ": sizeof_hdr is " + std::to_string(sizeofHdr) +
        " (NIfTI-1 needs 348, NIfTI-2 540)";
      return false;
    }
  }
  const int ndim = static_cast<int>(hdr->GetDim(0));
  if (ndim < 3 || ndim > 7)
  {
    this->HeaderError = std::string(this->FileName) + ": dim[0]=" + std::to_string(ndim) +
      " (need a 3D or 4D volume)";
    return false;
  }
  vtkTypeInt64 nvol = 1;
  for (int i = 4; i <= ndim; ++i)
  {
    nvol *= std::max<vtkTypeInt64>(1, hdr->GetDim(i));
  }
  for (int i = 0; i < 3; ++i)
  {
    this->Dimensions[i] = static_cast<int>(hdr->GetDim(i + 1));
    if (this->Dimensions[i] < 1)
    {
      this->HeaderError = std::string(this->FileName) + ": dimension " + std::to_string(i + 1) +
        " is " + std::to_string(hdr->GetDim(i + 1));
      return false;
    }
  }
  if (nvol > 65535)
  {
    this->HeaderError =
      std::string(this->FileName) + ": " + std::to_string(nvol) + " volumes is not plausible";
    return false;
  }
  // The header must not promise more voxels than the file can hold (compressed files are
  // checked when the data is read).
  const double voxels = double(this->Dimensions[0]) * this->Dimensions[1] * this->Dimensions[2] * nvol;
  const double bytes = voxels * hdr->GetBitPix() / 8.0 + hdr->GetVoxOffset();
  const std::string fn = this->FileName;
  const bool gz = fn.size() > 3 && fn.compare(fn.size() - 3, 3, ".gz") == 0;
  if (!gz && bytes > double(st.st_size))
  {
    this->HeaderError = fn + ": header promises " + std::to_string(static_cast<long long>(bytes)) +
      " bytes but the file has " + std::to_string(static_cast<long long>(st.st_size)) + " (truncated?)";
    return false;
  }
  this->NumberOfVolumes = static_cast<int>(nvol);

  double pix[3];
  for (int i = 0; i < 3; ++i)
  {
    pix[i] = std::fabs(hdr->GetPixDim(i + 1));
    if (!(pix[i] > 0) || !std::isfinite(pix[i]))
    {
      pix[i] = 1.0;
    }
  }
  this->SlicesReversed = reader->GetQFac() < 0;

  // A_vtk maps the NIfTI reader's data coordinates (spacing * vtk index) to RAS; nibabel's
  // choice of matrix: sform, then qform, then the base affine.
  vtkMatrix4x4* m = nullptr;
  if (hdr->GetSFormCode() > 0 && reader->GetSFormMatrix())
  {
    m = reader->GetSFormMatrix();
  }
  else if (hdr->GetQFormCode() > 0 && reader->GetQFormMatrix())
  {
    m = reader->GetQFormMatrix();
  }
  double a[3][4]; // vtk index -> RAS
  if (m)
  {
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        a[r][c] = m->GetElement(r, c) * pix[c];
      }
      a[r][3] = m->GetElement(r, 3);
    }
  }
  else
  {
    // nibabel's shape_zoom_affine(x_flip=True), expressed for the vtk index order.
    double nif[3][4] = { { -pix[0], 0, 0, (this->Dimensions[0] - 1) / 2.0 * pix[0] },
      { 0, pix[1], 0, -(this->Dimensions[1] - 1) / 2.0 * pix[1] },
      { 0, 0, pix[2], -(this->Dimensions[2] - 1) / 2.0 * pix[2] } };
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        a[r][c] = nif[r][c];
      }
      if (this->SlicesReversed)
      {
        a[r][3] += nif[r][2] * (this->Dimensions[2] - 1);
        a[r][2] = -nif[r][2];
      }
    }
  }
  // The affine in the file's own index order undoes the reader's slice reversal.
  for (int r = 0; r < 3; ++r)
  {
    double k = a[r][2], t = a[r][3];
    if (this->SlicesReversed)
    {
      t += k * (this->Dimensions[2] - 1);
      k = -k;
    }
    this->VoxelToRAS[4 * r + 0] = a[r][0];
    this->VoxelToRAS[4 * r + 1] = a[r][1];
    this->VoxelToRAS[4 * r + 2] = k;
    this->VoxelToRAS[4 * r + 3] = t;
  }
  this->VoxelToRAS[12] = this->VoxelToRAS[13] = this->VoxelToRAS[14] = 0;
  this->VoxelToRAS[15] = 1;

  return this->SplitAffine(a) && this->ProcessHeader();
}

//------------------------------------------------------------------------------
bool vtkBENIfTIReaderBase::SplitAffine(const double a[3][4])
{
  const std::string fn = this->FileName;
  // Split the affine into spacing (column norms) and a direction matrix (unit columns).
  for (int c = 0; c < 3; ++c)
  {
    const double n = std::sqrt(a[0][c] * a[0][c] + a[1][c] * a[1][c] + a[2][c] * a[2][c]);
    if (!(n > 0) || !std::isfinite(n))
    {
      this->HeaderError = fn + ": the voxel-to-world matrix is singular or not finite";
      return false;
    }
    this->Spacing[c] = n;
    for (int r = 0; r < 3; ++r)
    {
      this->Direction[3 * r + c] = a[r][c] / n;
    }
  }
  for (int r = 0; r < 3; ++r)
  {
    this->Origin[r] = a[r][3];
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkBENIfTIReaderBase::ReadMifHeader()
{
  // MRtrix's own format: the voxel index runs along the header's axes (storage order and
  // flips are undone when the data is read), world = transform * diag(vox) * index.
  try
  {
    const be::MifHeader h = be::readMifHeader(this->FileName);
    const long long nvol = h.dim.size() > 3 ? h.dim[3] : 1;
    if (nvol > 65535)
    {
      this->HeaderError = std::string(this->FileName) + ": " + std::to_string(nvol) + " volumes is not plausible";
      return false;
    }
    for (int i = 0; i < 3; ++i)
    {
      this->Dimensions[i] = static_cast<int>(h.dim[i]);
    }
    this->NumberOfVolumes = static_cast<int>(nvol);
    this->SlicesReversed = false;
    this->VoxelToRAS = be::mifVoxelToRAS(h);
  }
  catch (const std::exception& e)
  {
    this->HeaderError = e.what();
    return false;
  }
  double a[3][4];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      a[r][c] = this->VoxelToRAS[4 * r + c];
    }
  }
  return this->SplitAffine(a) && this->ProcessHeader();
}

//------------------------------------------------------------------------------
int vtkBENIfTIReaderBase::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  if (!this->ReadHeader())
  {
    vtkErrorMacro(<< this->HeaderError);
    return 0;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  int ext[6] = { 0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0, this->Dimensions[2] - 1 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), ext, 6);
  outInfo->Set(vtkDataObject::SPACING(), this->Spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), this->Origin, 3);
  outInfo->Set(vtkDataObject::DIRECTION(), this->Direction, 9);
  outInfo->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkBENIfTIReaderBase::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outInfo);
  output->Initialize();
  if (!this->ReadHeader())
  {
    vtkErrorMacro(<< this->HeaderError);
    return 0;
  }

  const int nc = this->NumberOfVolumes;
  const vtkIdType nvox = vtkIdType(this->Dimensions[0]) * this->Dimensions[1] * this->Dimensions[2];
  vtkNew<vtkFloatArray> data;
  data->SetName(this->GetArrayName());
  data->SetNumberOfComponents(nc);
  if (IsMif(this->FileName))
  {
    try
    {
      const std::vector<float> v = be::readMifData(this->FileName, be::readMifHeader(this->FileName));
      data->SetNumberOfTuples(nvox);
      vtkIdType nonFinite = 0;
      float* out = data->GetPointer(0);
      for (size_t i = 0; i < v.size(); ++i)
      {
        const bool ok = std::isfinite(v[i]);
        nonFinite += ok ? 0 : 1;
        out[i] = ok ? v[i] : 0.0f;
      }
      if (nonFinite)
      {
        vtkWarningMacro(<< this->FileName << ": " << nonFinite << " NaN/Inf voxel values were replaced by 0");
      }
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro(<< e.what());
      return 0;
    }
    return this->FinishOutput(data, outInfo, output);
  }

  vtkNew<vtkNIFTIImageReader> reader;
  ErrorCatcher catcher(reader);
  reader->SetFileName(this->FileName);
  reader->TimeAsVectorOn();
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  vtkDataArray* raw = img->GetPointData()->GetScalars();
  if (!catcher.Message.empty() || !raw || raw->GetNumberOfTuples() != nvox ||
    raw->GetNumberOfComponents() != this->NumberOfVolumes)
  {
    vtkErrorMacro(<< this->FileName << ": "
                  << (catcher.Message.empty() ? "could not read the voxel data (truncated?)"
                                              : Trim(catcher.Message)));
    return 0;
  }

  double slope = reader->GetRescaleSlope();
  double inter = reader->GetRescaleIntercept();
  if (slope == 0 || !std::isfinite(slope) || !std::isfinite(inter))
  {
    slope = 1;
    inter = 0;
  }
  data->SetNumberOfTuples(nvox);
  float* out = data->GetPointer(0);
  vtkIdType nonFinite = 0;
  const vtkIdType nvalues = nvox * nc;
  switch (raw->GetDataType())
  {
    vtkTemplateMacro(nonFinite = ScaleToFloat(
      static_cast<const VTK_TT*>(raw->GetVoidPointer(0)), nvalues, slope, inter, out));
    default:
      vtkErrorMacro(<< this->FileName << ": unsupported NIfTI data type " << raw->GetDataTypeAsString());
      return 0;
  }
  if (nonFinite)
  {
    vtkWarningMacro(<< this->FileName << ": " << nonFinite
                    << " NaN/Inf voxel values were replaced by 0");
  }

  return this->FinishOutput(data, outInfo, output);
}

//------------------------------------------------------------------------------
int vtkBENIfTIReaderBase::FinishOutput(vtkFloatArray* data, vtkInformation* outInfo, vtkImageData* output)
{
  vtkNew<vtkImageData> full;
  full->SetExtent(0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0, this->Dimensions[2] - 1);
  full->SetSpacing(this->Spacing);
  full->SetOrigin(this->Origin);
  full->SetDirectionMatrix(this->Direction);
  // Not the active scalars: ParaView 5.11's plane cutter crashed slicing a many-component
  // active-scalar array next to other float arrays.
  full->GetPointData()->AddArray(data);
  vtkNew<vtkDoubleArray> aff;
  aff->SetName("VoxelToRAS");
  aff->SetNumberOfTuples(16);
  for (int i = 0; i < 16; ++i)
  {
    aff->SetValue(i, this->VoxelToRAS[i]);
  }
  full->GetFieldData()->AddArray(aff);
  if (!this->ProcessOutput(full))
  {
    return 0;
  }

  vtkBEOutputImagePiece(full, outInfo, output);
  return 1;
}

//------------------------------------------------------------------------------
void vtkBENIfTIReaderBase::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "NumberOfVolumes: " << this->NumberOfVolumes << "\n";
}
