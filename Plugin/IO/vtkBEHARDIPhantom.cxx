#include "vtkBEHARDIPhantom.h"

#include "be/Phantom.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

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
  vtkDataObject::SetPointDataActiveScalarInfo(
    outInfo, VTK_FLOAT, this->NumberOfB0 + this->NumberOfDirections);
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEHARDIPhantom::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outInfo);
  output->Initialize();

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
  this->UpdateProgress(0.8);

  vtkNew<vtkImageData> full;
  full->SetExtent(0, d.dimensions[0] - 1, 0, d.dimensions[1] - 1, 0, d.dimensions[2] - 1);
  full->SetSpacing(d.voxelSize, d.voxelSize, d.voxelSize);
  full->SetOrigin(d.origin.data());
  vtkPointData* pd = full->GetPointData();
  pd->SetScalars(MakeArray<vtkFloatArray>("DWI", d.numVolumes, d.signal));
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

  int uext[6];
  outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), uext);
  const int* wext = full->GetExtent();
  if (uext[0] <= wext[0] && uext[1] >= wext[1] && uext[2] <= wext[2] && uext[3] >= wext[3] &&
    uext[4] <= wext[4] && uext[5] >= wext[5])
  {
    output->ShallowCopy(full);
  }
  else
  {
    output->SetExtent(uext);
    output->SetSpacing(full->GetSpacing());
    output->SetOrigin(full->GetOrigin());
    output->GetFieldData()->ShallowCopy(full->GetFieldData());
    output->GetPointData()->CopyStructuredData(full->GetPointData(), wext, uext);
    output->GetPointData()->SetActiveScalars("DWI");
  }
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
}
