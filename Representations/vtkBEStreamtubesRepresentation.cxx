#include "vtkBEStreamtubesRepresentation.h"

#include "vtkBEStreamtubesMapper.h"

#include "vtkObjectFactory.h"
#include "vtkPVLODActor.h"

namespace
{
vtkBEStreamtubesMapper* Tubes(vtkMapper* m)
{
  return static_cast<vtkBEStreamtubesMapper*>(m);
}
}

//------------------------------------------------------------------------------
vtkStandardNewMacro(vtkBEStreamtubesRepresentation);

//------------------------------------------------------------------------------
vtkBEStreamtubesRepresentation::vtkBEStreamtubesRepresentation()
{
  // Replace the superclass's mappers, keeping its picking set-up (process and composite ids
  // for parallel and multiblock selections, original point/cell ids).
  this->Mapper->Delete();
  this->LODMapper->Delete();
  vtkBEStreamtubesMapper* mapper = vtkBEStreamtubesMapper::New();
  mapper->SetProcessIdArrayName("vtkProcessId");
  mapper->SetCompositeIdArrayName("vtkCompositeIndex");
  this->Mapper = mapper;
  this->LODMapper = vtkBEStreamtubesMapper::New();
  this->SetArrayIdNames(nullptr, nullptr);

  // The replaced mappers need the pipeline and actor set up again.
  this->SetupDefaults();

  // vtkPVLODActor creates its shader property lazily; without this it made a new one per
  // frame, and every frame rebuilt the shaders.
  this->Actor->GetShaderProperty();
}

//------------------------------------------------------------------------------
vtkBEStreamtubesRepresentation::~vtkBEStreamtubesRepresentation() = default;

//------------------------------------------------------------------------------
// The setters only store uniforms in the mappers: no Modified() here or there, so no filter
// re-executes and no buffer is rebuilt. The view renders after any property change anyway.
void vtkBEStreamtubesRepresentation::SetTubeRadius(double r)
{
  Tubes(this->Mapper)->SetTubeRadius(r);
  Tubes(this->LODMapper)->SetTubeRadius(r);
}

double vtkBEStreamtubesRepresentation::GetTubeRadius()
{
  return Tubes(this->Mapper)->GetTubeRadius();
}

void vtkBEStreamtubesRepresentation::SetOutlineWidth(double w)
{
  Tubes(this->Mapper)->SetOutlineWidth(w);
  Tubes(this->LODMapper)->SetOutlineWidth(w);
}

double vtkBEStreamtubesRepresentation::GetOutlineWidth()
{
  return Tubes(this->Mapper)->GetOutlineWidth();
}

void vtkBEStreamtubesRepresentation::SetColorCoding(int c)
{
  Tubes(this->Mapper)->SetColorCoding(c);
  Tubes(this->LODMapper)->SetColorCoding(c);
}

int vtkBEStreamtubesRepresentation::GetColorCoding()
{
  return Tubes(this->Mapper)->GetColorCoding();
}

void vtkBEStreamtubesRepresentation::SetMaxDistance(double d)
{
  Tubes(this->Mapper)->SetMaxDistance(d);
  Tubes(this->LODMapper)->SetMaxDistance(d);
}

double vtkBEStreamtubesRepresentation::GetMaxDistance()
{
  return Tubes(this->Mapper)->GetMaxDistance();
}

void vtkBEStreamtubesRepresentation::SetISMIArrayName(const char* name)
{
  Tubes(this->Mapper)->SetISMIArrayName(name);
  Tubes(this->LODMapper)->SetISMIArrayName(name);
}

const char* vtkBEStreamtubesRepresentation::GetISMIArrayName()
{
  return Tubes(this->Mapper)->GetISMIArrayName();
}

void vtkBEStreamtubesRepresentation::SetDistanceArrayName(const char* name)
{
  Tubes(this->Mapper)->SetDistanceArrayName(name);
  Tubes(this->LODMapper)->SetDistanceArrayName(name);
}

const char* vtkBEStreamtubesRepresentation::GetDistanceArrayName()
{
  return Tubes(this->Mapper)->GetDistanceArrayName();
}

double vtkBEStreamtubesRepresentation::GetGPUBufferBytes()
{
  return static_cast<double>(Tubes(this->Mapper)->GetGPUBufferBytes());
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TubeRadius: " << this->GetTubeRadius() << "\n";
  os << indent << "OutlineWidth: " << this->GetOutlineWidth() << "\n";
  os << indent << "ColorCoding: " << this->GetColorCoding() << "\n";
  os << indent << "MaxDistance: " << this->GetMaxDistance() << "\n";
}
