#include "vtkBEDWIReader.h"

#include "be/Error.h"
#include "be/GradientTable.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"

#include <sys/stat.h>

vtkStandardNewMacro(vtkBEDWIReader);

namespace
{
bool IsFile(const std::string& p)
{
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string Stem(const std::string& path)
{
  for (const char* ext : { ".nii.gz", ".nii", ".NII.GZ", ".NII" })
  {
    const std::string e(ext);
    if (path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0)
    {
      return path.substr(0, path.size() - e.size());
    }
  }
  return path;
}

std::string Folder(const std::string& path)
{
  const auto p = path.rfind('/');
  return p == std::string::npos ? std::string(".") : path.substr(0, p);
}
}

//------------------------------------------------------------------------------
vtkBEDWIReader::vtkBEDWIReader() = default;

//------------------------------------------------------------------------------
vtkBEDWIReader::~vtkBEDWIReader()
{
  this->SetBValuesFile(nullptr);
  this->SetBVectorsFile(nullptr);
}

//------------------------------------------------------------------------------
bool vtkBEDWIReader::FindGradientFiles()
{
  this->UsedBVals.clear();
  this->UsedBVecs.clear();
  const std::string stem = Stem(this->FileName);
  const std::string dir = Folder(this->FileName);
  if (this->BValuesFile && *this->BValuesFile)
  {
    this->UsedBVals = this->BValuesFile;
  }
  else
  {
    for (const std::string& c : { stem + ".bval", stem + ".bvals", dir + "/bvals", dir + "/bval" })
    {
      if (IsFile(c))
      {
        this->UsedBVals = c;
        break;
      }
    }
  }
  if (this->BVectorsFile && *this->BVectorsFile)
  {
    this->UsedBVecs = this->BVectorsFile;
  }
  else
  {
    for (const std::string& c : { stem + ".bvec", stem + ".bvecs", dir + "/bvecs", dir + "/bvec" })
    {
      if (IsFile(c))
      {
        this->UsedBVecs = c;
        break;
      }
    }
  }
  if (this->UsedBVals.empty() || this->UsedBVecs.empty())
  {
    this->HeaderError = std::string(this->FileName) +
      ": no FSL gradient files found (looked for " + stem + ".bval[s]/.bvec[s] and " + dir +
      "/bvals, bvecs); set BValuesFile and BVectorsFile";
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkBEDWIReader::ProcessHeader()
{
  const std::string fn = this->FileName;
  auto endsWith = [&fn](const std::string& e) {
    return fn.size() >= e.size() && fn.compare(fn.size() - e.size(), e.size(), e) == 0;
  };
  if (endsWith(".mif") || endsWith(".mif.gz"))
  {
    // MRtrix keeps the gradients in the header (dw_scheme, scanner frame), and FSL bvecs
    // exported for another copy of the image may refer to other axes: refuse, say how.
    this->HeaderError = fn + ": a DWI in MRtrix format is not read (its dw_scheme is not used); "
      "convert it with: mrconvert " + fn + " -export_grad_fsl dwi.bvec dwi.bval dwi.nii.gz";
    return false;
  }
  if (!this->FindGradientFiles())
  {
    return false;
  }
  // Parse early so a count mismatch is reported before any voxel data is read.
  try
  {
    be::GradientTable g = be::readFSLGradients(this->UsedBVals, this->UsedBVecs);
    if (static_cast<int>(g.bvalues.size()) != this->NumberOfVolumes)
    {
      this->HeaderError = this->UsedBVals + ": " + std::to_string(g.bvalues.size()) +
        " gradient entries but " + std::string(this->FileName) + " has " +
        std::to_string(this->NumberOfVolumes) + " volumes";
      return false;
    }
  }
  catch (const std::exception& e)
  {
    this->HeaderError = e.what();
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkBEDWIReader::ProcessOutput(vtkImageData* img)
{
  be::GradientTable g;
  try
  {
    g = be::readFSLGradients(this->UsedBVals, this->UsedBVecs);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return false;
  }
  const auto world = be::fslToWorld(g.directions, this->VoxelToRAS);
  vtkNew<vtkDoubleArray> bvals;
  bvals->SetName("BValues");
  bvals->SetNumberOfTuples(static_cast<vtkIdType>(g.bvalues.size()));
  vtkNew<vtkDoubleArray> dirs;
  dirs->SetName("GradientDirections");
  dirs->SetNumberOfComponents(3);
  dirs->SetNumberOfTuples(static_cast<vtkIdType>(world.size()));
  for (size_t i = 0; i < g.bvalues.size(); ++i)
  {
    bvals->SetValue(static_cast<vtkIdType>(i), g.bvalues[i]);
    dirs->SetTypedTuple(static_cast<vtkIdType>(i), world[i].data());
  }
  img->GetFieldData()->AddArray(bvals);
  img->GetFieldData()->AddArray(dirs);
  return true;
}

//------------------------------------------------------------------------------
void vtkBEDWIReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BValuesFile: " << (this->BValuesFile ? this->BValuesFile : "(auto)") << "\n";
  os << indent << "BVectorsFile: " << (this->BVectorsFile ? this->BVectorsFile : "(auto)") << "\n";
}
