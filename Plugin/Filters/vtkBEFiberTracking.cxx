#include "vtkBEFiberTracking.h"

#include "vtkBEImageArrays.h"

#include "be/Tracking.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <memory>

vtkStandardNewMacro(vtkBEFiberTracking);

//------------------------------------------------------------------------------
vtkBEFiberTracking::vtkBEFiberTracking()
{
  this->SetNumberOfInputPorts(3);
  this->SetPeaksArrayName("Peaks");
}

//------------------------------------------------------------------------------
vtkBEFiberTracking::~vtkBEFiberTracking()
{
  this->SetPeaksArrayName(nullptr);
}

//------------------------------------------------------------------------------
int vtkBEFiberTracking::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  if (port == 2)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEFiberTracking::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Fibers cross piece boundaries: every rank needs the whole peak field, mask and seed set.
  for (int port = 0; port < 3; ++port)
  {
    for (int c = 0; c < inputVector[port]->GetNumberOfInformationObjects(); ++c)
    {
      vtkInformation* in = inputVector[port]->GetInformationObject(c);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
      if (in->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
      {
        in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
          in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
        in->Set(vtkStreamingDemandDrivenPipeline::EXACT_EXTENT(), 1);
      }
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEFiberTracking::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* image = vtkImageData::GetData(inputVector[0], 0);
  vtkDataSet* seedInput = vtkDataSet::GetData(inputVector[1], 0);
  vtkImageData* maskInput = vtkImageData::GetData(inputVector[2], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  output->Initialize();
  this->NumberOfSeeds = 0;
  if (!image)
  {
    vtkErrorMacro(<< "Fiber Tracking needs an image input");
    return 0;
  }

  // --- the peak field ---------------------------------------------------------------------
  std::string why;
  std::vector<float> peaks, peakValues, gfa;
  std::vector<uint8_t> peakCount, ismi, mask;
  const char* peaksName = this->PeaksArrayName ? this->PeaksArrayName : "Peaks";
  if (!vtkBEImageArrays::FloatArray(image, peaksName, 9, peaks, why))
  {
    vtkErrorMacro(<< "Fiber Tracking: " << why
                  << " (apply HARDI Model first, or set PeaksArrayName to a 9-component array)");
    return 0;
  }
  be::PeakField field;
  field.grid = vtkBEImageArrays::Grid(image);
  field.peaks = peaks.data();
  if (vtkBEImageArrays::ByteArray(image, "PeakCount", peakCount, why))
  {
    field.peakCount = peakCount.data();
  }
  if (vtkBEImageArrays::FloatArray(image, "PeakValues", 3, peakValues, why))
  {
    field.peakValues = peakValues.data();
  }
  if (vtkBEImageArrays::FloatArray(image, "GFA", 1, gfa, why))
  {
    field.gfa = gfa.data();
  }
  if (vtkBEImageArrays::ByteArray(image, "ISMI", ismi, why))
  {
    field.ismi = ismi.data();
  }
  if (maskInput)
  {
    const be::VoxelGrid mg = vtkBEImageArrays::Grid(maskInput);
    if (mg.dims != field.grid.dims)
    {
      vtkErrorMacro(<< "Fiber Tracking: the mask (" << mg.dims[0] << "x" << mg.dims[1] << "x"
                    << mg.dims[2] << ") is not on the peak image's grid (" << field.grid.dims[0]
                    << "x" << field.grid.dims[1] << "x" << field.grid.dims[2] << ")");
      return 0;
    }
    if (!vtkBEImageArrays::NonzeroMask(maskInput, mask, why))
    {
      vtkErrorMacro(<< "Fiber Tracking: " << why);
      return 0;
    }
    field.mask = mask.data();
  }

  be::TrackingParams params;
  params.stepSize = this->StepSize;
  params.integrator = this->Integrator == 1 ? be::TrackingParams::RK4 : be::TrackingParams::RK2;
  params.interpolation =
    this->Interpolation == 1 ? be::TrackingParams::Nearest : be::TrackingParams::Trilinear;
  params.maxAngle = this->MaxAngle;
  params.peakAngle = this->PeakAngle;
  params.peakAngleFallback = this->PeakAngleFallback;
  params.referenceLength = this->ReferenceLength;
  params.minLength = this->MinLength;
  params.maxLength = this->MaxLength;
  params.gfaThreshold = this->GFAThreshold;
  params.useIsmi = this->UseISMI;
  params.bidirectional = this->Bidirectional;

  // --- seeds ------------------------------------------------------------------------------
  std::vector<be::Vec3> seeds;
  const uint64_t jitter = static_cast<uint64_t>(static_cast<uint32_t>(this->RandomSeed));
  try
  {
    if (this->SeedType == SPHERE)
    {
      seeds = be::seedsInSphere(field.grid,
        { this->SeedCenter[0], this->SeedCenter[1], this->SeedCenter[2] }, this->SeedRadius,
        this->SeedsPerVoxel, jitter);
    }
    else if (this->SeedType == BOX)
    {
      seeds = be::seedsInBox(field.grid, { this->SeedBox[0], this->SeedBox[2], this->SeedBox[4] },
        { this->SeedBox[1], this->SeedBox[3], this->SeedBox[5] }, this->SeedsPerVoxel, jitter);
    }
    else if (auto* seedImage = vtkImageData::SafeDownCast(seedInput))
    {
      std::vector<uint8_t> seedMask;
      if (!vtkBEImageArrays::NonzeroMask(seedImage, seedMask, why))
      {
        vtkErrorMacro(<< "Fiber Tracking seeds: " << why);
        return 0;
      }
      seeds = be::seedsFromMask(vtkBEImageArrays::Grid(seedImage), seedMask.data(),
        this->SeedsPerVoxel, jitter);
    }
    else if (auto* seedPoints = vtkPointSet::SafeDownCast(seedInput))
    {
      const vtkIdType n = seedPoints->GetNumberOfPoints();
      seeds.resize(static_cast<size_t>(n));
      for (vtkIdType i = 0; i < n; ++i)
      {
        seedPoints->GetPoint(i, seeds[i].data());
      }
    }
    else
    {
      vtkErrorMacro(<< "Fiber Tracking: SeedType is 'Seeds input' but no seed mask image or point "
                       "set is connected to the Seeds port");
      return 0;
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Fiber Tracking seeds: " << e.what());
    return 0;
  }

  std::unique_ptr<be::Tracker> tracker;
  try
  {
    tracker.reset(new be::Tracker(field, params));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Fiber Tracking: " << e.what());
    return 0;
  }
  for (const std::string& w : tracker->warnings())
  {
    vtkWarningMacro(<< "Fiber Tracking: " << w);
  }

  // --- this rank's share of the seeds, tracked in parallel batches ------------------------
  const int piece = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  const int npieces =
    std::max(1, outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()));
  const auto range = be::seedRangeForRank(seeds.size(), piece, npieces);
  const size_t nlocal = range.second - range.first;
  this->NumberOfSeeds = static_cast<vtkIdType>(nlocal);
  std::vector<be::FiberResult> fibers(nlocal);
  vtkSMPThreadLocal<be::TrackingWorkspace> workspaces;
  const size_t batch = 4096;
  size_t outside = 0;
  for (size_t b0 = 0; b0 < nlocal && !this->CheckAbort(); b0 += batch)
  {
    const size_t b1 = std::min(nlocal, b0 + batch);
    vtkSMPTools::For(static_cast<vtkIdType>(b0), static_cast<vtkIdType>(b1),
      [&](vtkIdType begin, vtkIdType end) {
        be::TrackingWorkspace& ws = workspaces.Local();
        for (vtkIdType i = begin; i < end; ++i)
        {
          const size_t s = range.first + static_cast<size_t>(i);
          tracker->trackSeed(seeds[s], static_cast<int64_t>(s), ws, fibers[static_cast<size_t>(i)]);
        }
      });
    this->UpdateProgress(0.9 * double(b1) / double(std::max<size_t>(1, nlocal)));
  }

  // --- assemble polylines in seed order ---------------------------------------------------
  size_t npts = 0, nkept = 0;
  auto keep = [&](const be::FiberResult& f) {
    return f.points.size() >= 2 && f.length >= params.minLength;
  };
  for (const auto& f : fibers)
  {
    outside += f.seedOutsideVolume ? 1 : 0;
    if (keep(f))
    {
      npts += f.points.size();
      ++nkept;
    }
  }
  if (outside)
  {
    vtkWarningMacro(<< "Fiber Tracking: " << outside << " of " << nlocal
                    << " seeds lie outside the volume");
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(npts));
  vtkNew<vtkFloatArray> tangent, gfaOut, wmd, length;
  tangent->SetName("Tangent");
  tangent->SetNumberOfComponents(3);
  tangent->SetNumberOfTuples(static_cast<vtkIdType>(npts));
  gfaOut->SetName("GFA");
  gfaOut->SetNumberOfTuples(static_cast<vtkIdType>(npts));
  wmd->SetName("WMDistance");
  wmd->SetNumberOfTuples(static_cast<vtkIdType>(npts));
  vtkNew<vtkUnsignedCharArray> ismiOut, stop;
  ismiOut->SetName("ISMI");
  ismiOut->SetNumberOfTuples(static_cast<vtkIdType>(npts));
  length->SetName("Length");
  length->SetNumberOfTuples(static_cast<vtkIdType>(nkept));
  vtkNew<vtkIdTypeArray> seedId;
  seedId->SetName("SeedId");
  seedId->SetNumberOfTuples(static_cast<vtkIdType>(nkept));
  stop->SetName("StopReason");
  stop->SetNumberOfComponents(2);
  stop->SetNumberOfTuples(static_cast<vtkIdType>(nkept));
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfTuples(static_cast<vtkIdType>(nkept + 1));
  conn->SetNumberOfTuples(static_cast<vtkIdType>(npts));
  vtkIdType p = 0, c = 0;
  offsets->SetValue(0, 0);
  for (const auto& f : fibers)
  {
    if (!keep(f))
    {
      continue;
    }
    for (size_t i = 0; i < f.points.size(); ++i, ++p)
    {
      points->SetPoint(p, f.points[i].data());
      tangent->SetTypedTuple(p, f.tangents[i].data());
      gfaOut->SetValue(p, f.gfa[i]);
      wmd->SetValue(p, f.wmDistance[i]);
      ismiOut->SetValue(p, f.ismi[i]);
      conn->SetValue(p, p);
    }
    length->SetValue(c, static_cast<float>(f.length));
    seedId->SetValue(c, static_cast<vtkIdType>(f.seedId));
    stop->SetTypedComponent(c, 0, static_cast<unsigned char>(f.stopBackward));
    stop->SetTypedComponent(c, 1, static_cast<unsigned char>(f.stopForward));
    ++c;
    offsets->SetValue(c, p);
  }
  vtkNew<vtkCellArray> lines;
  lines->SetData(offsets, conn);
  output->SetPoints(points);
  output->SetLines(lines);
  output->GetPointData()->AddArray(tangent);
  output->GetPointData()->AddArray(gfaOut);
  output->GetPointData()->AddArray(ismiOut);
  output->GetPointData()->AddArray(wmd);
  output->GetCellData()->AddArray(length);
  output->GetCellData()->AddArray(seedId);
  output->GetCellData()->AddArray(stop);
  vtkNew<vtkStringArray> names;
  names->SetName("StopReasonNames");
  for (int r = 0; r < be::kNumStopReasons; ++r)
  {
    names->InsertNextValue(be::stopReasonName(static_cast<be::StopReason>(r)));
  }
  output->GetFieldData()->AddArray(names);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkBEFiberTracking::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SeedType: " << this->SeedType << "\n";
  os << indent << "SeedCenter: " << this->SeedCenter[0] << " " << this->SeedCenter[1] << " "
     << this->SeedCenter[2] << "\n";
  os << indent << "SeedRadius: " << this->SeedRadius << "\n";
  os << indent << "SeedsPerVoxel: " << this->SeedsPerVoxel << "\n";
  os << indent << "StepSize: " << this->StepSize << "\n";
  os << indent << "MaxAngle: " << this->MaxAngle << "\n";
  os << indent << "PeakAngle: " << this->PeakAngle << "\n";
  os << indent << "ReferenceLength: " << this->ReferenceLength << "\n";
  os << indent << "MinLength: " << this->MinLength << "\n";
  os << indent << "MaxLength: " << this->MaxLength << "\n";
  os << indent << "GFAThreshold: " << this->GFAThreshold << "\n";
  os << indent << "PeaksArrayName: " << (this->PeaksArrayName ? this->PeaksArrayName : "") << "\n";
}
