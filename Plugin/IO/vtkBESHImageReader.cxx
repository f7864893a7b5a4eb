#include "vtkBESHImageReader.h"

#include "be/GradientTable.h"
#include "be/SphericalHarmonics.h"

#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStringArray.h"

#include <Eigen/Dense>

vtkStandardNewMacro(vtkBESHImageReader);

//------------------------------------------------------------------------------
vtkBESHImageReader::vtkBESHImageReader() = default;
vtkBESHImageReader::~vtkBESHImageReader() = default;

//------------------------------------------------------------------------------
bool vtkBESHImageReader::ProcessHeader()
{
  this->Lmax = be::shLmaxFromCount(this->NumberOfVolumes);
  if (this->Lmax < 0)
  {
    this->HeaderError = std::string(this->FileName) + ": " +
      std::to_string(this->NumberOfVolumes) +
      " volumes is not an even-order SH coefficient count (1, 6, 15, 28, 45, 66, ...)";
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkBESHImageReader::ProcessOutput(vtkImageData* img)
{
  if (this->Basis == DESCOTEAUX07)
  {
    // Linear map from the file's coefficients to MRtrix/world coefficients: least squares
    // over many world directions d of  Y_mrtrix(d) c_out = Y_dipy(F R^T d) c_in.
    const int nc = be::shCoefficientCount(this->Lmax);
    const auto world = be::hemisphereDirections(std::max(300, 4 * nc));
    const auto src = be::worldToFSL(world, this->VoxelToRAS);
    const int n = static_cast<int>(world.size());
    Eigen::MatrixXd yTo(n, nc), yFrom(n, nc);
    std::vector<double> row;
    for (int i = 0; i < n; ++i)
    {
      be::shEvaluateDirection(be::SHBasis::MRtrix, this->Lmax, world[i][0], world[i][1], world[i][2], row);
      yTo.row(i) = Eigen::Map<Eigen::RowVectorXd>(row.data(), nc);
      be::shEvaluateDirection(be::SHBasis::Descoteaux07, this->Lmax, src[i][0], src[i][1], src[i][2], row);
      yFrom.row(i) = Eigen::Map<Eigen::RowVectorXd>(row.data(), nc);
    }
    const Eigen::MatrixXf m = yTo.colPivHouseholderQr().solve(yFrom).cast<float>();
    auto* sh = vtkFloatArray::SafeDownCast(img->GetPointData()->GetArray("SH"));
    const vtkIdType nt = sh->GetNumberOfTuples();
    float* p = sh->GetPointer(0);
    Eigen::VectorXf tmp(nc);
    for (vtkIdType t = 0; t < nt; ++t)
    {
      Eigen::Map<Eigen::VectorXf> c(p + t * nc, nc);
      tmp = m * c;
      c = tmp;
    }
  }
  vtkNew<vtkIntArray> lmax;
  lmax->SetName("SHLmax");
  lmax->InsertNextValue(this->Lmax);
  vtkNew<vtkStringArray> basis;
  basis->SetName("SHBasis");
  basis->InsertNextValue("MRtrix");
  img->GetFieldData()->AddArray(lmax);
  img->GetFieldData()->AddArray(basis);
  return true;
}

//------------------------------------------------------------------------------
void vtkBESHImageReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Basis: " << (this->Basis == MRTRIX ? "MRtrix" : "Descoteaux07") << "\n";
  os << indent << "Lmax: " << this->Lmax << "\n";
}
