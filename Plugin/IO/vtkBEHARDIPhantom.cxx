#include "vtkBEHARDIPhantom.h"

#include "be/Phantom.h"
#include "vtkBETractogramConversion.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkBEImagePiece.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cstring>

vtkStandardNewMacro(vtkBEHARDIPhantom);

namespace
{
template <typename ArrayT, typename T>
vtkSmartPointer<ArrayT> MakeArray(const char* name, int nc, const std::vector<T>& v)
{
  auto a = vtkSmartPointer<ArrayT>::New();
  a->SetName(name);
  a->SetNumberOfComponents(nc);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size() / nc));
  std::memcpy(a->GetPointer(0), v.data(), v.size() * sizeof(T));
  return a;
}
}

//------------------------------------------------------------------------------
vtkBEHARDIPhantom::vtkBEHARDIPhantom()
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(2);
}

//------------------------------------------------------------------------------
int vtkBEHARDIPhantom::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
    return 1;
  }
  return this->Superclass::FillOutputPortInformation(port, info);
}

//------------------------------------------------------------------------------
int vtkBEHARDIPhantom::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  int ext[6] = { 0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0, this->Dimensions[2] - 1 };
  double spacing[3] = { this->VoxelSize, this->VoxelSize, this->VoxelSize };
  double origin[3];
  for (int i = 0; i < 3; ++i)
  {
    origin[i] = -this->VoxelSize * (this->Dimensions[i] - 1) / 2.0;
  }
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), ext, 6);
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  outInfo->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  outputVector->GetInformationObject(1)->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEHARDIPhantom::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outInfo);
  output->Initialize();
  vtkInformation* fibersInfo = outputVector->GetInformationObject(1);
  vtkPolyData* fibersOut = vtkPolyData::GetData(fibersInfo);
  fibersOut->Initialize();

  be::PhantomParams p;
  p.configuration = static_cast<be::PhantomConfiguration>(this->Configuration);
  p.dimensions = { this->Dimensions[0], this->Dimensions[1], this->Dimensions[2] };
  p.voxelSize = this->VoxelSize;
  p.crossingAngle = this->CrossingAngle;
  p.bundleRadius = this->BundleRadius;
  p.bValue = this->BValue;
  p.numDirections = this->NumberOfDirections;
  p.numB0 = this->NumberOfB0;
  p.snr = this->SNR;
  p.seed = static_cast<uint64_t>(static_cast<uint32_t>(this->Seed));
  be::PhantomData d;
  try
  {
    d = be::makePhantom(p);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "HARDI phantom: " << e.what());
    return 0;
  }
  this->UpdateProgress(0.7);
  try
  {
    be::Tractogram t = be::makePhantomStreamlines(p, this->NumberOfFibers);
    const int piece = fibersInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
    const int npieces =
      std::max(1, fibersInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()));
    const size_t n = t.numStreamlines();
    vtkBETractogramConversion::ToPolyData(t, n * piece / npieces, n * (piece + 1) / npieces, fibersOut);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "HARDI phantom fibers: " << e.what());
    return 0;
  }
  this->UpdateProgress(0.8);

  vtkNew<vtkImageData> full;
  full->SetExtent(0, d.dimensions[0] - 1, 0, d.dimensions[1] - 1, 0, d.dimensions[2] - 1);
  full->SetSpacing(d.voxelSize, d.voxelSize, d.voxelSize);
  full->SetOrigin(d.origin.data());
  vtkPointData* pd = full->GetPointData();
  pd->AddArray(MakeArray<vtkFloatArray>("DWI", d.numVolumes, d.signal));
  pd->AddArray(MakeArray<vtkUnsignedCharArray>("BundleMask", 1, d.bundleMask));
  pd->AddArray(MakeArray<vtkUnsignedCharArray>("FiberCount", 1, d.fiberCount));
  pd->AddArray(MakeArray<vtkFloatArray>("TrueDirections", 9, d.trueDirections));
  pd->AddArray(MakeArray<vtkFloatArray>("Fractions", 3, d.fractions));

  vtkNew<vtkDoubleArray> bvals;
  bvals->SetName("BValues");
  vtkNew<vtkDoubleArray> dirs;
  dirs->SetName("GradientDirections");
  dirs->SetNumberOfComponents(3);
  for (int v = 0; v < d.numVolumes; ++v)
  {
    bvals->InsertNextValue(d.bvalues[v]);
    dirs->InsertNextTypedTuple(d.directions[v].data());
  }
  vtkNew<vtkDoubleArray> aff;
  aff->SetName("VoxelToRAS");
  const double m[16] = { d.voxelSize, 0, 0, d.origin[0], 0, d.voxelSize, 0, d.origin[1], 0, 0,
    d.voxelSize, d.origin[2], 0, 0, 0, 1 };
  for (double x : m)
  {
    aff->InsertNextValue(x);
  }
  full->GetFieldData()->AddArray(bvals);
  full->GetFieldData()->AddArray(dirs);
  full->GetFieldData()->AddArray(aff);

  vtkBEOutputImagePiece(full, outInfo, output);
  return 1;
}

//------------------------------------------------------------------------------
void vtkBEHARDIPhantom::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Configuration: " << this->Configuration << "\n";
  os << indent << "Dimensions: " << this->Dimensions[0] << " " << this->Dimensions[1] << " "
     << this->Dimensions[2] << "\n";
  os << indent << "VoxelSize: " << this->VoxelSize << "\n";
  os << indent << "CrossingAngle: " << this->CrossingAngle << "\n";
  os << indent << "BundleRadius: " << this->BundleRadius << "\n";
  os << indent << "BValue: " << this->BValue << "\n";
  os << indent << "NumberOfDirections: " << this->NumberOfDirections << "\n";
  os << indent << "NumberOfB0: " << this->NumberOfB0 << "\n";
  os << indent << "SNR: " << this->SNR << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "NumberOfFibers: " << this->NumberOfFibers << "\n";
}
