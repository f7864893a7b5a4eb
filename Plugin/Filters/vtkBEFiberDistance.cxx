#include "vtkBEFiberDistance.h"

#include "vtkBEGeometryInput.h"

#include "be/FiberDistance.h"

#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

vtkStandardNewMacro(vtkBEFiberDistance);

//------------------------------------------------------------------------------
vtkBEFiberDistance::vtkBEFiberDistance()
{
  this->SetNumberOfInputPorts(2);
  this->SetResultArrayName("HullDistance");
  this->SetBundleArrayName("Bundle");
}

//------------------------------------------------------------------------------
vtkBEFiberDistance::~vtkBEFiberDistance()
{
  this->SetResultArrayName(nullptr);
  this->SetBundleArrayName(nullptr);
}

//------------------------------------------------------------------------------
int vtkBEFiberDistance::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEFiberDistance::ComputeInputUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const bool hasSurface = inputVector[1]->GetNumberOfInformationObjects() > 0;
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  if (hasSurface)
  {
    // Each rank measures its own piece of the fibers against the whole surface.
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(),
      outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()));
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(),
      outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()));
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(),
      outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS()));
    vtkInformation* s = inputVector[1]->GetInformationObject(0);
    s->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
    s->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
  }
  else
  {
    // The default hull needs every fiber.
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEFiberDistance::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0], 0);
  vtkPolyData* surface = vtkPolyData::GetData(inputVector[1], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPointSet* output = vtkPointSet::GetData(outInfo);
  const bool hasSurface = inputVector[1]->GetNumberOfInformationObjects() > 0;
  if (!hasSurface && outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0)
  {
    output->Initialize(); // every rank read all fibers; piece 0 carries them
    return 1;
  }
  output->ShallowCopy(input);
  if (!input || input->GetNumberOfPoints() == 0)
  {
    vtkErrorMacro(<< "Fiber Distance: the input has no points");
    return 0;
  }
  if (hasSurface && !surface)
  {
    vtkErrorMacro(<< "Fiber Distance: the Surface input is not a polydata");
    return 0;
  }
  const char* name = this->ResultArrayName && *this->ResultArrayName ? this->ResultArrayName : "HullDistance";

  be::FiberHullParams p;
  p.voxelSize = this->VoxelSize;
  p.fiberRadius = this->FiberRadius;
  p.closingSteps = this->ClosingSteps;
  p.dilationSteps = this->DilationSteps;
  p.smoothingIterations = this->SmoothingIterations;
  p.smoothingStrength = this->SmoothingStrength;
  p.keepOutsideFibers = this->KeepOutsideFibers;

  std::string why;
  vtkBEGeometryInput::Fibers fibers;
  vtkBEGeometryInput::Surface surf;
  be::FiberDistanceResult r;
  try
  {
    if (surface)
    {
      if (!vtkBEGeometryInput::GetSurface(surface, surf, why))
      {
        vtkErrorMacro(<< "Fiber Distance: " << why);
        return 0;
      }
      vtkBEGeometryInput::Points pts;
      vtkBEGeometryInput::GetPoints(input, pts);
      be::FiberView v;
      v.points = pts.xyz;
      v.numPoints = pts.count;
      r = be::computeFiberDistance(v, &surf.view, p, nullptr, vtkBEGeometryInput::Progress(this));
    }
    else
    {
      if (!vtkBEGeometryInput::GetFibers(input, this->BundleArrayName, fibers, why))
      {
        vtkErrorMacro(<< "Fiber Distance: " << why << " (connect a Surface, or fibers for their own hull)");
        return 0;
      }
      r = be::computeFiberDistance(fibers.view, nullptr, p, fibers.hasLabels ? fibers.labels.data() : nullptr,
        vtkBEGeometryInput::Progress(this));
    }
  }
  catch (const be::Aborted&)
  {
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Fiber Distance: " << e.what());
    return 0;
  }
  for (const std::string& w : r.warnings)
  {
    vtkWarningMacro(<< "Fiber Distance: " << w);
  }
  this->Signed = r.isSigned;
  vtkNew<vtkFloatArray> d;
  d->SetName(name);
  d->SetNumberOfTuples(static_cast<vtkIdType>(r.distance.size()));
  std::copy(r.distance.begin(), r.distance.end(), d->GetPointer(0));
  output->GetPointData()->AddArray(d);
  output->GetPointData()->SetActiveScalars(name);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkBEFiberDistance::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ResultArrayName: " << (this->ResultArrayName ? this->ResultArrayName : "") << "\n";
  os << indent << "VoxelSize: " << this->VoxelSize << "\n";
  os << indent << "FiberRadius: " << this->FiberRadius << "\n";
  os << indent << "ClosingSteps: " << this->ClosingSteps << "\n";
  os << indent << "DilationSteps: " << this->DilationSteps << "\n";
  os << indent << "SmoothingIterations: " << this->SmoothingIterations << "\n";
  os << indent << "SmoothingStrength: " << this->SmoothingStrength << "\n";
  os << indent << "KeepOutsideFibers: " << this->KeepOutsideFibers << "\n";
  os << indent << "BundleArrayName: " << (this->BundleArrayName ? this->BundleArrayName : "") << "\n";
}
