#include "vtkBEFiberHullRepresentation.h"

#include "vtkBEFiberHullMapper.h"
#include "vtkBEFiberHullOverlayActor.h"
#include "vtkBEFiberHullSilhouetteMapper.h"

#include "vtkActor.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODActor.h"
#include "vtkInformation.h"
#include "vtkPVRenderView.h"
#include "vtkPVRenderViewDataDeliveryManager.h"
#include "vtkProcessModule.h"
#include "vtkRenderer.h"

namespace
{
vtkBEFiberHullMapper* Hull(vtkMapper* m)
{
  return static_cast<vtkBEFiberHullMapper*>(m);
}
}

// Forwards a setter to both hull mappers, then re-decides the render pass. No Modified().
#define BE_HULL_FORWARD(call)                                                                      \
  Hull(this->Mapper)->call;                                                                        \
  Hull(this->LODMapper)->call;                                                                     \
  this->UpdateTranslucency()

//------------------------------------------------------------------------------
vtkStandardNewMacro(vtkBEFiberHullRepresentation);

//------------------------------------------------------------------------------
vtkBEFiberHullRepresentation::vtkBEFiberHullRepresentation()
{
  // Replace the superclass's mappers, keeping its picking set-up (process and composite ids
  // for parallel and multiblock selections).
  this->Mapper->Delete();
  this->LODMapper->Delete();
  vtkBEFiberHullMapper* mapper = vtkBEFiberHullMapper::New();
  mapper->SetProcessIdArrayName("vtkProcessId");
  mapper->SetCompositeIdArrayName("vtkCompositeIndex");
  this->Mapper = mapper;
  this->LODMapper = vtkBEFiberHullMapper::New();
  this->SetArrayIdNames(nullptr, nullptr);
  this->SetupDefaults();

  // vtkPVLODActor creates its shader property lazily; without this it made a new one per
  // frame, and every frame rebuilt the shaders.
  this->Actor->GetShaderProperty();

  this->SilhouetteMapper = vtkBEFiberHullSilhouetteMapper::New();
  this->SilhouetteMapper->SetHull(this->Actor, Hull(this->Mapper), Hull(this->LODMapper));
  Hull(this->Mapper)->SetSilhouettes(this->SilhouetteMapper);
  Hull(this->LODMapper)->SetSilhouettes(this->SilhouetteMapper);
  this->SilhouetteActor = vtkBEFiberHullOverlayActor::New();
  this->SilhouetteActor->SetMapper(this->SilhouetteMapper);
  this->SilhouetteActor->SetPickable(0);
  this->SilhouetteActor->SetVisibility(0);
}

//------------------------------------------------------------------------------
vtkBEFiberHullRepresentation::~vtkBEFiberHullRepresentation()
{
  this->SilhouetteActor->Delete();
  this->SilhouetteMapper->Delete();
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullRepresentation::AddToView(vtkView* view)
{
  if (vtkPVRenderView* rview = vtkPVRenderView::SafeDownCast(view))
  {
    rview->GetRenderer()->AddActor(this->SilhouetteActor);
  }
  return this->Superclass::AddToView(view);
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullRepresentation::RemoveFromView(vtkView* view)
{
  if (vtkPVRenderView* rview = vtkPVRenderView::SafeDownCast(view))
  {
    rview->GetRenderer()->RemoveActor(this->SilhouetteActor);
  }
  return this->Superclass::RemoveFromView(view);
}

//------------------------------------------------------------------------------
int vtkBEFiberHullRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  vtkPVView* view = vtkPVView::SafeDownCast(inInfo->Get(vtkPVView::VIEW()));
  auto manager = view
    ? vtkPVRenderViewDataDeliveryManager::SafeDownCast(view->GetDeliveryManager())
    : nullptr;
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    vtkPVView::SetPiece(inInfo, this, this->MultiBlockMaker->GetOutputDataObject(0), 0, 1);
    if (manager)
    {
      manager->SetDeliverToAllProcesses(this, true, false, 1);
    }
  }
  else if (request_type == vtkPVView::REQUEST_UPDATE_LOD())
  {
    if (vtkDataObject* lod = vtkPVView::GetPieceLOD(inInfo, this, 0))
    {
      vtkPVView::SetPieceLOD(inInfo, this, lod, 0, 1);
      if (manager)
      {
        manager->SetDeliverToAllProcesses(this, true, true, 1);
      }
    }
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    // a hull split across rendering ranks must go through depth peeling (ordered
    // compositing), not the blended route
    vtkProcessModule* pm = vtkProcessModule::GetProcessModule();
    this->SilhouetteMapper->SetDistributed(pm && pm->GetNumberOfLocalPartitions() > 1);
    this->SilhouetteMapper->SetWholeHull(vtkPVView::GetDeliveredPiece(inInfo, this, 1),
      vtkPVView::GetDeliveredPieceLOD(inInfo, this, 1));
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullRepresentation::SetVisibility(bool val)
{
  this->Superclass::SetVisibility(val);
  this->SilhouetteActor->SetVisibility(val ? 1 : 0);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullRepresentation::UpdateTranslucency()
{
  const bool translucent = Hull(this->Mapper)->NeedsTranslucency();
  if ((this->Actor->GetForceTranslucent() != 0) != translucent)
  {
    this->Actor->SetForceTranslucent(translucent);
  }
}

//------------------------------------------------------------------------------
int vtkBEFiberHullRepresentation::GetShaderBuilds()
{
  return Hull(this->Mapper)->GetShaderBuilds();
}

int vtkBEFiberHullRepresentation::GetBufferBuilds()
{
  return Hull(this->Mapper)->GetBufferBuilds();
}

//------------------------------------------------------------------------------
vtkBEFiberHullMapper* vtkBEFiberHullRepresentation::GetHullMapper()
{
  return Hull(this->Mapper);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullRepresentation::SetCutawayMode(int m)
{
  BE_HULL_FORWARD(SetCutawayMode(m));
}

int vtkBEFiberHullRepresentation::GetCutawayMode()
{
  return Hull(this->Mapper)->GetCutawayMode();
}

void vtkBEFiberHullRepresentation::SetMarkerPosition(double x, double y, double z)
{
  BE_HULL_FORWARD(SetMarkerPosition(x, y, z));
}

void vtkBEFiberHullRepresentation::SetMarkerRadius(double r)
{
  BE_HULL_FORWARD(SetMarkerRadius(r));
}

void vtkBEFiberHullRepresentation::SetCutawayRadius(double r)
{
  BE_HULL_FORWARD(SetCutawayRadius(r));
}

void vtkBEFiberHullRepresentation::SetCutawaySmoothness(double s)
{
  BE_HULL_FORWARD(SetCutawaySmoothness(s));
}

void vtkBEFiberHullRepresentation::SetFacingThreshold(double t)
{
  BE_HULL_FORWARD(SetFacingThreshold(t));
}

void vtkBEFiberHullRepresentation::SetPlaneOrigin(double x, double y, double z)
{
  BE_HULL_FORWARD(SetPlaneOrigin(x, y, z));
}

void vtkBEFiberHullRepresentation::SetPlaneNormal(double x, double y, double z)
{
  BE_HULL_FORWARD(SetPlaneNormal(x, y, z));
}

void vtkBEFiberHullRepresentation::SetPlaneOutlineColor(double r, double g, double b)
{
  BE_HULL_FORWARD(SetPlaneOutlineColor(r, g, b));
}

void vtkBEFiberHullRepresentation::SetPlaneOutlineWidth(double w)
{
  BE_HULL_FORWARD(SetPlaneOutlineWidth(w));
}

void vtkBEFiberHullRepresentation::SetCutawayOpacity(double a)
{
  BE_HULL_FORWARD(SetCutawayOpacity(a));
}

void vtkBEFiberHullRepresentation::SetIntersectionMarking(bool on)
{
  BE_HULL_FORWARD(SetIntersectionMarking(on));
}

void vtkBEFiberHullRepresentation::SetOverlapArrayName(const char* name)
{
  BE_HULL_FORWARD(SetOverlapArrayName(name));
}

void vtkBEFiberHullRepresentation::SetIntersectionOpacity(double a)
{
  BE_HULL_FORWARD(SetIntersectionOpacity(a));
}

void vtkBEFiberHullRepresentation::SetIntersectionColor(double r, double g, double b)
{
  BE_HULL_FORWARD(SetIntersectionColor(r, g, b));
}

void vtkBEFiberHullRepresentation::SetIntersectionWidth(double w)
{
  BE_HULL_FORWARD(SetIntersectionWidth(w));
}

void vtkBEFiberHullRepresentation::SetDitheredTransparency(bool on)
{
  BE_HULL_FORWARD(SetDitheredTransparency(on));
}

void vtkBEFiberHullRepresentation::SetFarWallOnly(bool on)
{
  BE_HULL_FORWARD(SetFarWallOnly(on));
}

void vtkBEFiberHullRepresentation::SetSilhouetteWidth(double w)
{
  this->SilhouetteMapper->SetWidth(w);
}

void vtkBEFiberHullRepresentation::SetSilhouetteColor(double r, double g, double b)
{
  this->SilhouetteMapper->SetColor(r, g, b);
}

void vtkBEFiberHullRepresentation::SetSilhouetteDepthThreshold(double t)
{
  this->SilhouetteMapper->SetDepthThreshold(t);
}
void vtkBEFiberHullRepresentation::SetAlwaysDepthPeel(bool on)
{
  this->SilhouetteMapper->SetAlwaysDepthPeel(on);
}
int vtkBEFiberHullRepresentation::GetSilhouettePass()
{
  return this->SilhouetteMapper->GetSilhouettePass();
}

//------------------------------------------------------------------------------
int vtkBEFiberHullRepresentation::GetTranslucencyRoute()
{
  return this->SilhouetteMapper->GetTranslucencyRoute();
}

//------------------------------------------------------------------------------
void vtkBEFiberHullRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CutawayMode: " << this->GetCutawayMode() << "\n";
  os << indent << "SilhouetteWidth: " << this->SilhouetteMapper->GetWidth() << "\n";
}
