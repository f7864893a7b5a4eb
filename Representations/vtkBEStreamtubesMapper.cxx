#include "vtkBEStreamtubesMapper.h"

#include "vtkBEStreamtubesMapperHelper.h"

#include "vtkObjectFactory.h"

//------------------------------------------------------------------------------
vtkStandardNewMacro(vtkBEStreamtubesMapper);

//------------------------------------------------------------------------------
vtkBEStreamtubesMapper::vtkBEStreamtubesMapper()
{
  this->ValueArraysTime.Modified();
}

//------------------------------------------------------------------------------
vtkBEStreamtubesMapper::~vtkBEStreamtubesMapper() = default;

//------------------------------------------------------------------------------
vtkCompositeMapperHelper2* vtkBEStreamtubesMapper::CreateHelper()
{
  return vtkBEStreamtubesMapperHelper::New();
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapper::SetISMIArrayName(const char* name)
{
  std::string value = name ? name : "";
  if (value != this->ISMIArrayName)
  {
    this->ISMIArrayName = value;
    // the helpers rebuild their vertex buffers; no Modified(): the data did not change
    this->ValueArraysTime.Modified();
  }
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapper::SetDistanceArrayName(const char* name)
{
  std::string value = name ? name : "";
  if (value != this->DistanceArrayName)
  {
    this->DistanceArrayName = value;
    this->ValueArraysTime.Modified();
  }
}

//------------------------------------------------------------------------------
size_t vtkBEStreamtubesMapper::GetGPUBufferBytes()
{
  size_t bytes = 0;
  for (auto& helper : this->Helpers)
  {
    if (auto h = vtkBEStreamtubesMapperHelper::SafeDownCast(helper.second))
    {
      bytes += h->GetGPUBufferBytes();
    }
  }
  return bytes;
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TubeRadius: " << this->TubeRadius << "\n";
  os << indent << "OutlineWidth: " << this->OutlineWidth << "\n";
  os << indent << "ColorCoding: " << this->ColorCoding << "\n";
  os << indent << "MaxDistance: " << this->MaxDistance << "\n";
  os << indent << "ISMIArrayName: " << this->ISMIArrayName << "\n";
  os << indent << "DistanceArrayName: " << this->DistanceArrayName << "\n";
}
