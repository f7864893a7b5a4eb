#include "vtkBEStreamtubesRepresentation.h"

#include "vtkBEStreamtubesMapper.h"

#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODActor.h"
#include "vtkPVRenderView.h"

#include <algorithm>
#include <cmath>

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

void vtkBEStreamtubesRepresentation::SetDepthMode(int m)
{
  Tubes(this->Mapper)->SetDepthMode(m);
  Tubes(this->LODMapper)->SetDepthMode(m);
}

int vtkBEStreamtubesRepresentation::GetDepthMode()
{
  return Tubes(this->Mapper)->GetDepthMode();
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

int vtkBEStreamtubesRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  // The superclass has just set VisibleDataBounds as the view's geometry bounds; set them
  // again, grown by the radius. The view asks on every update, also after a property change
  // that only changed the radius, so the bounds follow it without re-executing anything.
  if (request_type == vtkPVView::REQUEST_UPDATE() &&
    vtkMath::AreBoundsInitialized(this->VisibleDataBounds))
  {
    vtkMatrix4x4* m = this->Actor->GetMatrix();
    // the radius is in world units; the bounds are in data units (before the actor's matrix)
    double scale = 1.0;
    for (int j = 0; j < 3; ++j)
    {
      const double c = std::sqrt(m->GetElement(0, j) * m->GetElement(0, j) +
        m->GetElement(1, j) * m->GetElement(1, j) + m->GetElement(2, j) * m->GetElement(2, j));
      scale = j == 0 ? c : std::min(scale, c);
    }
    const double grow = this->GetTubeRadius() / std::max(scale, 1e-12);
    double bounds[6];
    for (int i = 0; i < 3; ++i)
    {
      bounds[2 * i] = this->VisibleDataBounds[2 * i] - grow;
      bounds[2 * i + 1] = this->VisibleDataBounds[2 * i + 1] + grow;
    }
    vtkPVRenderView::SetGeometryBounds(inInfo, this, bounds, m);
  }
  return 1;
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
  os << indent << "DepthMode: " << this->GetDepthMode() << "\n";
  os << indent << "MaxDistance: " << this->GetMaxDistance() << "\n";
}
