#include "vtkBEHARDIModel.h"

#include "vtkCellData.h"

#include "vtkBEImageArrays.h"

#include "be/HARDIModel.h"
#include "be/SingleFiberResponse.h"
#include "be/SphericalHarmonics.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <array>
#include <memory>
#include <vector>

vtkStandardNewMacro(vtkBEHARDIModel);

namespace
{
template <typename ArrayT>
vtkSmartPointer<ArrayT> NewArray(const char* name, int nc, vtkIdType n)
{
  auto a = vtkSmartPointer<ArrayT>::New();
  a->SetName(name);
  a->SetNumberOfComponents(nc);
  a->SetNumberOfTuples(n);
  return a;
}
}

//------------------------------------------------------------------------------
vtkBEHARDIModel::vtkBEHARDIModel()
{
  this->SetNumberOfInputPorts(2);
}

//------------------------------------------------------------------------------
void vtkBEHARDIModel::SetResponse(double r0, double r2, double r4, double r6, double r8)
{
  const double r[5] = { r0, r2, r4, r6, r8 };
  if (!std::equal(r, r + 5, this->Response))
  {
    std::copy(r, r + 5, this->Response);
    this->Modified();
  }
}

//------------------------------------------------------------------------------
int vtkBEHARDIModel::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkBEHARDIModel::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0], 0);
  vtkImageData* maskImage = vtkImageData::GetData(inputVector[1], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  output->Initialize();
  if (!input)
  {
    vtkErrorMacro(<< "HARDI Model needs an image input");
    return 0;
  }
  const vtkIdType n = input->GetNumberOfPoints();
  vtkDataArray* dwi = input->GetPointData()->GetArray("DWI");
  vtkDataArray* shIn = dwi ? nullptr : input->GetPointData()->GetArray("SH");
  if (!dwi && !shIn)
  {
    vtkErrorMacro(<< "HARDI Model: the input has neither a 'DWI' array (DWI Reader, HARDI Phantom) "
                     "nor an 'SH' array (SH Image Reader)");
    return 0;
  }

  be::HARDIModelParams params;
  params.csa = this->Model != QBALL;
  params.csd = this->Model == CSD;
  params.shOrder = params.csd ? this->CSDSHOrder : this->SHOrder;
  params.lambda = this->Lambda;
  params.b0Threshold = this->B0Threshold;
  params.minSeparationAngle = this->MinSeparationAngle;
  params.relativePeakThreshold = this->RelativePeakThreshold;
  params.maxPeaks = this->MaxPeaks;
  params.peakOverlapFit = this->PeakOverlapFit;
  params.ismiGFAThreshold = this->ISMIGFAThreshold;
  params.ismiMultipleRatio = this->ISMIMultipleRatio;
  params.sphereSubdivisions = this->SphereSubdivisions;

  std::vector<uint8_t> mask;
  if (maskImage)
  {
    std::string why;
    if (maskImage->GetNumberOfPoints() != n || !vtkBEImageArrays::NonzeroMask(maskImage, mask, why))
    {
      vtkErrorMacro(<< "HARDI Model: the mask must be an image on the input's grid ("
                    << maskImage->GetNumberOfPoints() << " points vs " << n << ")");
      return 0;
    }
  }

  int shInComponents = 0;
  std::unique_ptr<be::HARDIModel> model;
  vtkNew<vtkDoubleArray> responseArray;
  responseArray->SetName("Response");
  try
  {
    if (dwi)
    {
      vtkDataArray* bv = input->GetFieldData()->GetArray("BValues");
      vtkDataArray* gd = input->GetFieldData()->GetArray("GradientDirections");
      if (!bv || !gd || gd->GetNumberOfComponents() != 3)
      {
        vtkErrorMacro(<< "HARDI Model: no gradient table (field data 'BValues' and 3-component "
                         "'GradientDirections'); read the DWI with the DWI Reader");
        return 0;
      }
      if (bv->GetNumberOfTuples() != dwi->GetNumberOfComponents() ||
        gd->GetNumberOfTuples() != dwi->GetNumberOfComponents())
      {
        vtkErrorMacro(<< "HARDI Model: the gradient table has " << bv->GetNumberOfTuples()
                      << " entries but the DWI array has " << dwi->GetNumberOfComponents()
                      << " volumes");
        return 0;
      }
      std::vector<double> bvals(static_cast<size_t>(bv->GetNumberOfTuples()));
      std::vector<std::array<double, 3>> dirs(bvals.size());
      for (size_t i = 0; i < bvals.size(); ++i)
      {
        bvals[i] = bv->GetComponent(static_cast<vtkIdType>(i), 0);
        gd->GetTuple(static_cast<vtkIdType>(i), dirs[i].data());
      }
      if (params.csd)
      {
        const bool given = std::any_of(
          std::begin(this->Response), std::end(this->Response), [](double r) { return r != 0; });
        if (given)
        {
          params.csdResponse.assign(std::begin(this->Response), std::end(this->Response));
        }
        else
        {
          // The response is estimated on the same shell and b0s the deconvolution uses.
          be::HARDIModelParams shellParams = params;
          shellParams.csd = false;
          const be::HARDIModel shellModel(shellParams, bvals, dirs);
          std::vector<float> copy;
          const float* signal = nullptr;
          vtkFloatArray* f = vtkFloatArray::SafeDownCast(dwi);
          if (f)
          {
            signal = f->GetPointer(0);
          }
          else
          {
            copy.resize(static_cast<size_t>(n) * static_cast<size_t>(dwi->GetNumberOfComponents()));
            for (vtkIdType v = 0; v < n; ++v)
            {
              for (int c = 0; c < dwi->GetNumberOfComponents(); ++c)
              {
                copy[static_cast<size_t>(v * dwi->GetNumberOfComponents() + c)] =
                  static_cast<float>(dwi->GetComponent(v, c));
              }
            }
            signal = copy.data();
          }
          be::ResponseParams rp;
          rp.faThreshold = this->ResponseFAThreshold;
          rp.maxVoxels = static_cast<size_t>(this->ResponseVoxels);
          rp.lmax = params.shOrder;
          try
          {
            const be::SingleFiberResponse r = be::estimateResponse(shellModel, signal,
              static_cast<size_t>(n), mask.empty() ? nullptr : mask.data(), rp);
            params.csdResponse = r.coefficients;
          }
          catch (const std::runtime_error& e)
          {
            vtkErrorMacro(<< "HARDI Model (CSD): " << e.what()
                          << " (properties ResponseFAThreshold, Mask or Response)");
            return 0;
          }
        }
      }
      model.reset(new be::HARDIModel(params, bvals, dirs));
      if (params.csd)
      {
        for (double r : params.csdResponse)
        {
          responseArray->InsertNextValue(r);
        }
        const size_t used = model->shellVolumes().size() + model->b0Volumes().size();
        if (used < bvals.size())
        {
          vtkWarningMacro(<< "HARDI Model (CSD): single-shell deconvolution of the shell at b = "
                          << model->shellBValue() << "; " << bvals.size() - used
                          << " volumes of other shells are ignored");
        }
      }
    }
    else
    {
      const int lmax = be::shLmaxFromCount(shIn->GetNumberOfComponents());
      if (lmax < 0)
      {
        vtkErrorMacro(<< "HARDI Model: the SH array has " << shIn->GetNumberOfComponents()
                      << " components, not an even-order coefficient count");
        return 0;
      }
      if (lmax < 2)
      {
        vtkErrorMacro(<< "HARDI Model: SH of order 0 carry no direction");
        return 0;
      }
      params.shOrder = std::min(lmax, 8);
      if (lmax > 8)
      {
        vtkWarningMacro(<< "HARDI Model: SH of order " << lmax << " truncated to order 8");
      }
      shInComponents = shIn->GetNumberOfComponents();
      model.reset(new be::HARDIModel(params));
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "HARDI Model: " << e.what());
    return 0;
  }

  const int nc = model->numCoefficients();
  auto sh = NewArray<vtkFloatArray>("SH", nc, n);
  auto gfa = NewArray<vtkFloatArray>("GFA", 1, n);
  auto peaks = NewArray<vtkFloatArray>("Peaks", 9, n);
  auto peakValues = NewArray<vtkFloatArray>("PeakValues", 3, n);
  auto peakCount = NewArray<vtkUnsignedCharArray>("PeakCount", 1, n);
  auto ismi = NewArray<vtkUnsignedCharArray>("ISMI", 1, n);
  auto ismiIndex = NewArray<vtkFloatArray>("ISMIIndex", 1, n);

  const int nvol = dwi ? dwi->GetNumberOfComponents() : 0;
  vtkFloatArray* dwiFloat = vtkFloatArray::SafeDownCast(dwi);
  vtkFloatArray* shFloat = vtkFloatArray::SafeDownCast(shIn);
  struct ThreadState
  {
    std::shared_ptr<be::HARDIModel::Workspace> ws; // vtkSMPThreadLocal needs copyable state
    std::vector<float> buffer;
  };
  vtkSMPThreadLocal<ThreadState> local;
  const be::HARDIModel& m = *model;
  auto work = [&](vtkIdType begin, vtkIdType end) {
    ThreadState& ts = local.Local();
    if (!ts.ws)
    {
      ts.ws = std::make_shared<be::HARDIModel::Workspace>(m);
      ts.buffer.resize(static_cast<size_t>(std::max(nvol, shInComponents)));
    }
    be::VoxelResult r;
    for (vtkIdType v = begin; v < end; ++v)
    {
      if (!mask.empty() && !mask[static_cast<size_t>(v)])
      {
        r = be::VoxelResult();
      }
      else if (dwi)
      {
        const float* s = dwiFloat ? dwiFloat->GetPointer(v * nvol) : nullptr;
        if (!s)
        {
          for (int c = 0; c < nvol; ++c)
          {
            ts.buffer[c] = static_cast<float>(dwi->GetComponent(v, c));
          }
          s = ts.buffer.data();
        }
        m.fitVoxel(s, *ts.ws, r);
      }
      else
      {
        const float* c = shFloat ? shFloat->GetPointer(v * shInComponents) : nullptr;
        if (!c)
        {
          for (int k = 0; k < shInComponents; ++k)
          {
            ts.buffer[k] = static_cast<float>(shIn->GetComponent(v, k));
          }
          c = ts.buffer.data();
        }
        m.fromSH(c, *ts.ws, r);
      }
      std::copy_n(r.sh.data(), nc, sh->GetPointer(v * nc));
      gfa->SetValue(v, r.gfa);
      std::copy_n(r.peaks.data(), 9, peaks->GetPointer(v * 9));
      std::copy_n(r.peakValues.data(), 3, peakValues->GetPointer(v * 3));
      peakCount->SetValue(v, r.peakCount);
      ismi->SetValue(v, r.ismi);
      ismiIndex->SetValue(v, r.ismiIndex);
    }
  };
  // Batches between which progress is reported and abort checked.
  const vtkIdType batch = std::max<vtkIdType>(4096, n / 50);
  for (vtkIdType b0 = 0; b0 < n; b0 += batch)
  {
    if (this->CheckAbort())
    {
      return 1;
    }
    vtkSMPTools::For(b0, std::min(n, b0 + batch), work);
    this->UpdateProgress(double(std::min(n, b0 + batch)) / double(n));
  }

  output->CopyStructure(input);
  output->GetPointData()->PassData(input->GetPointData());
  output->GetPointData()->RemoveArray("DWI");
  output->GetPointData()->RemoveArray("SH");
  output->GetFieldData()->PassData(input->GetFieldData());
  output->GetCellData()->PassData(input->GetCellData()); // ghost cells of a distributed piece
  if (responseArray->GetNumberOfTuples() > 0)
  {
    output->GetFieldData()->AddArray(responseArray);
  }
  for (vtkDataArray* a : { static_cast<vtkDataArray*>(sh), static_cast<vtkDataArray*>(gfa),
         static_cast<vtkDataArray*>(peaks), static_cast<vtkDataArray*>(peakValues),
         static_cast<vtkDataArray*>(peakCount), static_cast<vtkDataArray*>(ismi),
         static_cast<vtkDataArray*>(ismiIndex) })
  {
    output->GetPointData()->AddArray(a);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkBEHARDIModel::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Model: " << (this->Model == CSA ? "CSA" : this->Model == QBALL ? "QBall" : "CSD")
     << "\n";
  os << indent << "SHOrder: " << this->SHOrder << "\n";
  os << indent << "CSDSHOrder: " << this->CSDSHOrder << "\n";
  os << indent << "Response: " << this->Response[0] << " " << this->Response[1] << " "
     << this->Response[2] << " " << this->Response[3] << " " << this->Response[4] << "\n";
  os << indent << "ResponseFAThreshold: " << this->ResponseFAThreshold << "\n";
  os << indent << "ResponseVoxels: " << this->ResponseVoxels << "\n";
  os << indent << "Lambda: " << this->Lambda << "\n";
  os << indent << "B0Threshold: " << this->B0Threshold << "\n";
  os << indent << "MinSeparationAngle: " << this->MinSeparationAngle << "\n";
  os << indent << "RelativePeakThreshold: " << this->RelativePeakThreshold << "\n";
  os << indent << "MaxPeaks: " << this->MaxPeaks << "\n";
  os << indent << "PeakOverlapFit: " << this->PeakOverlapFit << "\n";
  os << indent << "ISMIGFAThreshold: " << this->ISMIGFAThreshold << "\n";
  os << indent << "ISMIMultipleRatio: " << this->ISMIMultipleRatio << "\n";
  os << indent << "SphereSubdivisions: " << this->SphereSubdivisions << "\n";
}
