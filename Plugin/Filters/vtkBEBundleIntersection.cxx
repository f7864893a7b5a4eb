#include "vtkBEBundleIntersection.h"

#include "vtkBEGeometryInput.h"

#include "be/BundleIntersection.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

vtkStandardNewMacro(vtkBEBundleIntersection);

//------------------------------------------------------------------------------
vtkBEBundleIntersection::vtkBEBundleIntersection()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(2);
}

//------------------------------------------------------------------------------
vtkBEBundleIntersection::~vtkBEBundleIntersection() = default;

//------------------------------------------------------------------------------
vtkImageData* vtkBEBundleIntersection::GetMaskOutput()
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(1));
}

//------------------------------------------------------------------------------
int vtkBEBundleIntersection::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 0 ? "vtkPolyData" : "vtkPointSet");
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEBundleIntersection::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkPolyData" : "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEBundleIntersection::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  // The mask's extent depends on the data; it is one piece, set in RequestData.
  vtkInformation* mask = outputVector->GetInformationObject(1);
  mask->Set(CAN_PRODUCE_SUB_EXTENT(), 0);
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEBundleIntersection::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  for (int port = 0; port < 2; ++port)
  {
    if (vtkInformation* in = inputVector[port]->GetInformationObject(0))
    {
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEBundleIntersection::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* hullIn = vtkPolyData::GetData(inputVector[0], 0);
  vtkPointSet* bundle = vtkPointSet::GetData(inputVector[1], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  vtkImageData* mask = vtkImageData::GetData(outputVector, 1);
  output->Initialize();
  mask->Initialize();
  this->OverlapVolume = 0;
  if (outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0)
  {
    return 1;
  }
  if (!hullIn || hullIn->GetNumberOfPoints() == 0)
  {
    vtkErrorMacro(<< "Bundle Intersection: the hull input is empty");
    return 0;
  }
  if (!bundle || bundle->GetNumberOfPoints() == 0)
  {
    vtkErrorMacro(<< "Bundle Intersection: the Bundle input is empty");
    return 0;
  }
  std::string why;
  vtkBEGeometryInput::Surface hull;
  if (!vtkBEGeometryInput::GetSurface(hullIn, hull, why))
  {
    vtkErrorMacro(<< "Bundle Intersection: the hull input: " << why << " (apply Fiber Hull to fibers first)");
    return 0;
  }
  // The second bundle: fibers when it has line cells and no polygons, else a surface.
  vtkBEGeometryInput::Fibers fibers;
  vtkBEGeometryInput::Surface other;
  bool asFibers = false;
  vtkPolyData* bundlePoly = vtkPolyData::SafeDownCast(bundle);
  if (bundlePoly && bundlePoly->GetNumberOfPolys() + bundlePoly->GetNumberOfStrips() > 0)
  {
    if (!vtkBEGeometryInput::GetSurface(bundlePoly, other, why))
    {
      vtkErrorMacro(<< "Bundle Intersection: the Bundle input: " << why);
      return 0;
    }
  }
  else
  {
    if (!vtkBEGeometryInput::GetFibers(bundle, nullptr, fibers, why))
    {
      vtkErrorMacro(<< "Bundle Intersection: the Bundle input: " << why << " (give fibers or a closed surface)");
      return 0;
    }
    asFibers = true;
  }
  be::BundleIntersectionParams p;
  p.voxelSize = this->VoxelSize;
  p.fiberHull.fiberRadius = this->FiberRadius;
  p.fiberHull.closingSteps = this->ClosingSteps;
  p.fiberHull.dilationSteps = this->DilationSteps;
  be::BundleIntersectionResult r;
  try
  {
    r = be::intersectBundles(hull.view, asFibers ? &fibers.view : nullptr, asFibers ? nullptr : &other.view, p,
      vtkBEGeometryInput::Progress(this));
  }
  catch (const be::Aborted&)
  {
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Bundle Intersection: " << e.what());
    return 0;
  }
  for (const std::string& w : r.warnings)
  {
    vtkWarningMacro(<< "Bundle Intersection: " << w);
  }
  this->OverlapVolume = r.overlapVolume;

  output->ShallowCopy(hullIn);
  vtkNew<vtkFloatArray> overlap;
  overlap->SetName("Overlap");
  overlap->SetNumberOfTuples(static_cast<vtkIdType>(r.overlap.size()));
  std::copy(r.overlap.begin(), r.overlap.end(), overlap->GetPointer(0));
  output->GetPointData()->AddArray(overlap);
  vtkNew<vtkDoubleArray> vol;
  vol->SetName("OverlapVolume");
  vol->InsertNextValue(r.overlapVolume);
  vtkNew<vtkFieldData> fd;
  fd->ShallowCopy(hullIn->GetFieldData());
  fd->AddArray(vol);
  output->SetFieldData(fd);

  const be::OverlapImage& img = r.image;
  mask->SetOrigin(img.origin[0], img.origin[1], img.origin[2]);
  mask->SetSpacing(img.spacing, img.spacing, img.spacing);
  mask->SetExtent(0, img.dims[0] - 1, 0, img.dims[1] - 1, 0, img.dims[2] - 1);
  // The extent is known only now; downstream image consumers read it from the pipeline too.
  const int whole[6] = { 0, img.dims[0] - 1, 0, img.dims[1] - 1, 0, img.dims[2] - 1 };
  outputVector->GetInformationObject(1)->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole, 6);
  vtkNew<vtkUnsignedCharArray> m;
  m->SetName("OverlapMask");
  m->SetNumberOfTuples(static_cast<vtkIdType>(img.mask.size()));
  std::copy(img.mask.begin(), img.mask.end(), m->GetPointer(0));
  mask->GetPointData()->SetScalars(m);
  vtkNew<vtkDoubleArray> vol2;
  vol2->SetName("OverlapVolume");
  vol2->InsertNextValue(r.overlapVolume);
  mask->GetFieldData()->AddArray(vol2);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkBEBundleIntersection::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "VoxelSize: " << this->VoxelSize << "\n";
  os << indent << "FiberRadius: " << this->FiberRadius << "\n";
  os << indent << "ClosingSteps: " << this->ClosingSteps << "\n";
  os << indent << "DilationSteps: " << this->DilationSteps << "\n";
  os << indent << "OverlapVolume: " << this->OverlapVolume << "\n";
}
