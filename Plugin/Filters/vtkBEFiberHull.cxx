#include "vtkBEFiberHull.h"

#include "vtkBEGeometryInput.h"

#include "be/FiberHull.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTypeInt64Array.h"

vtkStandardNewMacro(vtkBEFiberHull);

namespace
{
void AddScalar(vtkFieldData* fd, const char* name, double v)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(v);
  fd->AddArray(a);
}
}

//------------------------------------------------------------------------------
vtkBEFiberHull::vtkBEFiberHull()
{
  this->SetBundleArrayName("Bundle");
}

//------------------------------------------------------------------------------
vtkBEFiberHull::~vtkBEFiberHull()
{
  this->SetBundleArrayName(nullptr);
}

//------------------------------------------------------------------------------
int vtkBEFiberHull::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEFiberHull::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // A hull needs all fibers: every rank asks for the whole input.
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEFiberHull::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  output->Initialize();
  if (outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0)
  {
    return 1; // piece 0 holds the hull
  }
  vtkBEGeometryInput::Fibers fibers;
  std::string why;
  if (!vtkBEGeometryInput::GetFibers(input, this->BundleArrayName, fibers, why))
  {
    vtkErrorMacro(<< "Fiber Hull: " << why);
    return 0;
  }
  be::FiberHullParams p;
  p.voxelSize = this->VoxelSize;
  p.fiberRadius = this->FiberRadius;
  p.closingSteps = this->ClosingSteps;
  p.dilationSteps = this->DilationSteps;
  p.smoothingIterations = this->SmoothingIterations;
  p.smoothingStrength = this->SmoothingStrength;
  p.smoothing = this->SmoothingMethod == LAPLACIAN ? be::FiberHullParams::Smoothing::Laplacian
                                                   : be::FiberHullParams::Smoothing::Taubin;
  p.keepOutsideFibers = this->KeepOutsideFibers;
  p.fillCavities = this->FillCavities;

  be::FiberHullResult r;
  try
  {
    r = be::computeFiberHull(fibers.view, p, fibers.hasLabels ? fibers.labels.data() : nullptr,
      vtkBEGeometryInput::Progress(this));
  }
  catch (const be::Aborted&)
  {
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Fiber Hull: " << e.what());
    return 0;
  }
  for (const std::string& w : r.warnings)
  {
    vtkWarningMacro(<< "Fiber Hull: " << w);
  }

  const vtkIdType np = static_cast<vtkIdType>(r.mesh.numPoints());
  const vtkIdType nt = static_cast<vtkIdType>(r.mesh.numTriangles());
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(np);
  std::copy(r.mesh.points.begin(), r.mesh.points.end(), xyz->GetPointer(0));
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(np);
  std::copy(r.mesh.normals.begin(), r.mesh.normals.end(), normals->GetPointer(0));
  vtkNew<vtkTypeInt64Array> offsets, conn;
  offsets->SetNumberOfTuples(nt + 1);
  conn->SetNumberOfTuples(3 * nt);
  for (vtkIdType t = 0; t <= nt; ++t)
  {
    offsets->SetValue(t, 3 * t);
  }
  std::copy(r.mesh.triangles.begin(), r.mesh.triangles.end(), conn->GetPointer(0));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, conn);
  vtkNew<vtkIntArray> bundle, hull;
  bundle->SetName("Bundle");
  hull->SetName("HullId");
  bundle->SetNumberOfTuples(nt);
  hull->SetNumberOfTuples(nt);
  std::copy(r.triangleBundle.begin(), r.triangleBundle.end(), bundle->GetPointer(0));
  std::copy(r.triangleComponent.begin(), r.triangleComponent.end(), hull->GetPointer(0));

  output->SetPoints(points);
  output->SetPolys(polys);
  output->GetPointData()->SetNormals(normals);
  output->GetCellData()->AddArray(bundle);
  output->GetCellData()->AddArray(hull);
  AddScalar(output->GetFieldData(), "HullVolume", r.hullVolume);
  AddScalar(output->GetFieldData(), "RasterizedFiberVolume", r.fiberVolume);
  AddScalar(output->GetFieldData(), "VoxelSize", r.voxelSize);
  AddScalar(output->GetFieldData(), "FiberRadius", r.fiberRadius);
  AddScalar(output->GetFieldData(), "SparseGridBytes", static_cast<double>(r.peakGridBytes));
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkBEFiberHull::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "VoxelSize: " << this->VoxelSize << "\n";
  os << indent << "FiberRadius: " << this->FiberRadius << "\n";
  os << indent << "ClosingSteps: " << this->ClosingSteps << "\n";
  os << indent << "DilationSteps: " << this->DilationSteps << "\n";
  os << indent << "SmoothingIterations: " << this->SmoothingIterations << "\n";
  os << indent << "SmoothingStrength: " << this->SmoothingStrength << "\n";
  os << indent << "SmoothingMethod: " << this->SmoothingMethod << "\n";
  os << indent << "KeepOutsideFibers: " << this->KeepOutsideFibers << "\n";
  os << indent << "FillCavities: " << this->FillCavities << "\n";
  os << indent << "BundleArrayName: " << (this->BundleArrayName ? this->BundleArrayName : "") << "\n";
}
