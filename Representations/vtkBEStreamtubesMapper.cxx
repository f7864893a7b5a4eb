#include "vtkBEStreamtubesMapper.h"

#include "vtkBEStreamtubesMapperHelper.h"

#include "vtkMath.h"
#include "vtkObjectFactory.h"

#include <algorithm>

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
void vtkBEStreamtubesMapper::ComputeBounds()
{
  // The superclass keeps Bounds as they are while its cache is valid: hand it back its own
  // values, so the radius is added once.
  if (this->HavePointBounds)
  {
    std::copy(this->PointBounds, this->PointBounds + 6, this->Bounds);
  }
  this->Superclass::ComputeBounds();
  std::copy(this->Bounds, this->Bounds + 6, this->PointBounds);
  this->HavePointBounds = true;
  if (vtkMath::AreBoundsInitialized(this->Bounds))
  {
    for (int i = 0; i < 3; ++i)
    {
      this->Bounds[2 * i] -= this->TubeRadius;
      this->Bounds[2 * i + 1] += this->TubeRadius;
    }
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
  os << indent << "DepthMode: " << this->DepthMode << "\n";
  os << indent << "MaxDistance: " << this->MaxDistance << "\n";
  os << indent << "ISMIArrayName: " << this->ISMIArrayName << "\n";
  os << indent << "DistanceArrayName: " << this->DistanceArrayName << "\n";
}
