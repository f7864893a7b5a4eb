#include "vtkBEFiberHullSilhouetteMapper.h"
#include "vtkBEDataLeaves.h"

#include "vtkBEFiberHullMapper.h"
#include "vtkBEFiberHullOverlayActor.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCompositeDataDisplayAttributes.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkMatrix3x3.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLFXAAFilter.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkInformation.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderPass.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLRenderer.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPVLODActor.h"
#include "vtkPropCollection.h"
#include "vtkProperty.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "vtkBEFiberHullSilhouetteFS.h"

//------------------------------------------------------------------------------
vtkStandardNewMacro(vtkBEFiberHullSilhouetteMapper);

namespace
{
// With BE_SILHOUETTE_TIMING set, each pass is timed between glFinish() calls and printed
// (what the passes cost; it stalls the pipeline, so not for frame-time benchmarks).
bool SilhouetteTiming()
{
  static const bool on = std::getenv("BE_SILHOUETTE_TIMING") != nullptr;
  return on;
}

std::chrono::steady_clock::time_point Mark(bool finish)
{
  if (finish)
  {
    glFinish();
  }
  return std::chrono::steady_clock::now();
}
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::GrownBox(const int rect[4], int x0, int y0, int w, int h,
  int& bx0, int& by0, int& bx1, int& by1) const
{
  // the edge pass reads the depth up to the line width (plus a pixel) beyond the rectangle
  const int grow = static_cast<int>(std::ceil(this->Width)) + 1;
  bx0 = std::max(0, rect[0] - x0 - grow);
  by0 = std::max(0, rect[1] - y0 - grow);
  bx1 = std::min(w, rect[0] - x0 + rect[2] + grow);
  by1 = std::min(h, rect[1] - y0 + rect[3] + grow);
}

//------------------------------------------------------------------------------
vtkBEFiberHullSilhouetteMapper::vtkBEFiberHullSilhouetteMapper()
{
  this->SetScalarVisibility(0);
  for (vtkBEFiberHullMapper* m : { this->DepthMapper.Get(), this->DepthLODMapper.Get(),
         this->OwnMapper.Get(), this->OwnLODMapper.Get() })
  {
    m->SetScalarVisibility(0);
    m->SetAlphaCut(0.5);
  }
  for (vtkBEFiberHullMapper* m : { this->FarMapper.Get(), this->FarLODMapper.Get() })
  {
    m->SetScalarVisibility(0); // (no cutaway: the whole hull)
    // (drawn during selection renders too, into its own target: no part in the selection)
    m->SetPopulateSelectionSettings(0);
  }
  // only depth matters: no lighting work
  this->DepthActor->GetProperty()->SetLighting(false);
}

//------------------------------------------------------------------------------
vtkBEFiberHullSilhouetteMapper::~vtkBEFiberHullSilhouetteMapper()
{
  // the GL resources go with the window (ReleaseGraphicsResources); without a context only
  // the objects are freed
  if (this->Framebuffer)
  {
    this->Framebuffer->Delete();
  }
  for (vtkObject* o : { static_cast<vtkObject*>(this->DepthTexture),
         static_cast<vtkObject*>(this->FarFramebuffer), static_cast<vtkObject*>(this->FarTexture),
         static_cast<vtkObject*>(this->DeferFramebuffer),
         static_cast<vtkObject*>(this->DeferDepth), static_cast<vtkObject*>(this->DeferColor),
         static_cast<vtkObject*>(this->OwnFramebuffer), static_cast<vtkObject*>(this->OwnTexture) })
  {
    if (o)
    {
      o->Delete();
    }
  }
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::SetHull(
  vtkPVLODActor* actor, vtkBEFiberHullMapper* mapper, vtkBEFiberHullMapper* lod)
{
  this->HullActor = actor;
  this->HullMapper = mapper;
  this->HullLODMapper = lod;
}

//------------------------------------------------------------------------------
double* vtkBEFiberHullSilhouetteMapper::GetBounds()
{
  if (this->HullMapper && this->HullMapper->GetInputDataObject(0, 0))
  {
    return this->HullMapper->GetBounds();
  }
  vtkMath::UninitializeBounds(this->Bounds);
  return this->Bounds;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  for (vtkBEFiberHullMapper* m : { this->DepthMapper.Get(), this->DepthLODMapper.Get(),
         this->FarMapper.Get(), this->FarLODMapper.Get(), this->OwnMapper.Get(),
         this->OwnLODMapper.Get() })
  {
    m->ReleaseGraphicsResources(win);
  }
  for (vtkOpenGLFramebufferObject* f :
    { this->Framebuffer, this->FarFramebuffer, this->OwnFramebuffer, this->DeferFramebuffer })
  {
    if (f)
    {
      f->ReleaseGraphicsResources(win);
    }
  }
  for (vtkTextureObject* t : { this->DepthTexture, this->FarTexture, this->OwnTexture,
         this->DeferDepth, this->DeferColor })
  {
    if (t)
    {
      t->ReleaseGraphicsResources(win);
    }
  }
  if (this->Quad)
  {
    this->Quad->ReleaseGraphicsResources(win);
    this->Quad.reset();
  }
  if (this->FXAA)
  {
    this->FXAA->ReleaseGraphicsResources();
  }
  this->Superclass::ReleaseGraphicsResources(win);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::FollowPlacement(vtkActor* actor, vtkMatrix4x4* placement)
{
  // the hull actor's placement, without touching the matrix when it did not change
  this->HullActor->GetMatrix(placement);
  vtkMatrix4x4* current = actor->GetUserMatrix();
  bool same = current != nullptr;
  for (int i = 0; same && i < 16; ++i)
  {
    same = current->GetElement(i / 4, i % 4) == placement->GetElement(i / 4, i % 4);
  }
  if (!same)
  {
    vtkNew<vtkMatrix4x4> copy;
    copy->DeepCopy(placement);
    actor->SetUserMatrix(copy);
  }
}

//------------------------------------------------------------------------------
vtkBEFiberHullMapper* vtkBEFiberHullSilhouetteMapper::SelectHullMapper()
{
  // vtkPVLODActor::SelectMapper's rules: the one with input, else the LOD one when enabled
  auto has = [](vtkMapper* m) { return m && m->GetInputDataObject(0, 0); };
  if (!has(this->HullMapper))
  {
    return has(this->HullLODMapper) ? this->HullLODMapper : nullptr;
  }
  if (!has(this->HullLODMapper))
  {
    return this->HullMapper;
  }
  return this->HullActor->GetEnableLOD() ? this->HullLODMapper : this->HullMapper;
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullSilhouetteMapper::BlendableLook() const
{
  // What vtkActor::HasTranslucentPolygonalGeometry looks at, without ForceTranslucent, plus
  // what the blended draw cannot reproduce: it must be an opaque surface with one look for
  // both walls and no textures, whose face culling is only the property's.
  vtkProperty* prop = this->HullActor->GetProperty();
  if (prop->GetOpacity() < 1.0 || prop->GetRepresentation() != VTK_SURFACE ||
    prop->GetNumberOfTextures() > 0 || this->HullActor->GetTexture() ||
    this->HullActor->GetBackfaceProperty())
  {
    return false;
  }
  for (vtkBEFiberHullMapper* m : { this->HullMapper, this->HullLODMapper })
  {
    if (m && m->GetInputDataObject(0, 0) && m->HasTranslucentPolygonalGeometry())
    {
      return false;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullSilhouetteMapper::HullNeedsTranslucency() const
{
  return this->HullActor && this->HullMapper && this->HullActor->GetVisibility() &&
    this->HullMapper->NeedsTranslucency();
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::PrepareFrame(vtkRenderer* ren, vtkActor* self)
{
  if (ren->GetSelector() || !this->HullActor || !this->HullMapper)
  {
    return; // a selection renders with whatever the last frame decided
  }
  const bool wants = this->HullNeedsTranslucency();
  bool blended = wants && !this->AlwaysDepthPeel && !this->Distributed && this->BlendableLook();
  // The hull's actor must render after this one (so the route is set before it draws); for
  // the blended route nothing else may need the translucent pass or blend after it.
  int index = 0;
  int selfIndex = -1;
  int hullIndex = -1;
  {
    vtkPropCollection* props = ren->GetViewProps();
    vtkCollectionSimpleIterator it;
    props->InitTraversal(it);
    for (vtkProp* p = props->GetNextProp(it); p; p = props->GetNextProp(it), ++index)
    {
      if (p == self)
      {
        selfIndex = index;
      }
      else if (p == this->HullActor)
      {
        hullIndex = index;
      }
      else if (!blended || !p->GetVisibility())
      {
        continue;
      }
      else if (auto* other = vtkBEFiberHullOverlayActor::SafeDownCast(p))
      {
        auto* m = vtkBEFiberHullSilhouetteMapper::SafeDownCast(other->GetMapper());
        blended = !(m && m->HullNeedsTranslucency());
      }
      else if (p->IsA("vtkVolume") || p->HasTranslucentPolygonalGeometry())
      {
        blended = false;
      }
    }
  }
  const bool ordered = selfIndex >= 0 && hullIndex > selfIndex;
  this->Ordered = ordered;
  blended = blended && ordered;
  this->Route = !wants ? 0 : (blended ? 1 : 2);
  // VTK applies FXAA after the translucent pass, before the volumetric one, where the
  // blended fragments are drawn: it would smooth the opaque image's hard edge where the cut
  // begins (the hull missing behind its soft rim: fiber-colored specks along the rim) and
  // leave the blended fragments out. On this route the renderer's FXAA waits for
  // RenderBlended, which runs it over the finished image.
  this->RestoreFXAA(ren);
  if (this->Route == 1 && ren->GetUseFXAA())
  {
    ren->UseFXAAOff();
    this->FXAAHeld = true;
  }
  this->Pass = 0;
  this->SetFarDepth(nullptr); // (until this frame's far wall is drawn)
  // which way the hull is wound is decided on the whole hull: a rank's piece is open
  this->HullMapper->SetOrientationData(this->Distributed ? this->WholeHull : nullptr);
  if (this->HullLODMapper)
  {
    this->HullLODMapper->SetOrientationData(this->Distributed ? this->WholeHullLOD : nullptr);
  }
  // One hull draw for the hull and its silhouettes where the hull is opaque and whole here
  // (see RenderDeferred). Not on the blended route: there the silhouettes follow what is
  // seen of the partly transparent fragments too (the depth pass keeps those over half
  // opaque), which the opaque draw leaves out.
  // Nor where the hull is drawn translucent anyway (its Opacity, its colors), dithered (the
  // depth pass leaves the dither's holes out), or where a render pass of VTK's (ambient
  // occlusion, value rendering, hidden-line removal, shadows) or a framebuffer that is not a
  // plain single-sample 8-bit one takes the opaque pass: the offscreen image reproduces only
  // a plain draw.
  const char* separate = std::getenv("BE_SILHOUETTE_DEPTH_PASS");
  vtkInformation* keys = this->HullActor->GetPropertyKeys();
  this->DeferArmed = this->Width > 0.0 && this->Route == 0 && !this->Distributed && ordered &&
    !(separate && *separate && *separate != '0') && this->HullActor->GetVisibility() &&
    !(this->HullMapper->GetDitheredTransparency() && this->HullMapper->HasPartialOpacity()) &&
    !this->HullActor->HasTranslucentPolygonalGeometry() &&
    !(keys && keys->Has(vtkOpenGLRenderPass::RenderPasses())) &&
    PlainFramebuffer(static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow())->GetState());
  const bool force = wants && !blended;
  if ((this->HullActor->GetForceTranslucent() != 0) != force)
  {
    this->HullActor->SetForceTranslucent(force);
  }
  const int layer =
    blended ? vtkBEFiberHullMapper::OPAQUE_ONLY : vtkBEFiberHullMapper::ALL_FRAGMENTS;
  this->HullMapper->SetRenderLayer(layer);
  if (this->HullLODMapper)
  {
    this->HullLODMapper->SetRenderLayer(layer);
  }
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::RestoreFXAA(vtkRenderer* ren)
{
  if (this->FXAAHeld)
  {
    ren->UseFXAAOn();
    this->FXAAHeld = false;
  }
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullSilhouetteMapper::RenderBlended(vtkRenderer* ren)
{
  const bool drawn = this->DrawBlended(ren);
  if (this->FXAAHeld)
  {
    // the renderer's FXAA, held back by PrepareFrame, now over the image with the blended
    // fragments (before the overlays, as VTK orders it)
    auto* oren = vtkOpenGLRenderer::SafeDownCast(ren);
    if (oren && !ren->GetSelector())
    {
      if (!this->FXAA)
      {
        this->FXAA = vtkSmartPointer<vtkOpenGLFXAAFilter>::New();
      }
      if (ren->GetFXAAOptions())
      {
        this->FXAA->UpdateConfiguration(ren->GetFXAAOptions());
      }
      this->FXAA->Execute(oren);
    }
    this->RestoreFXAA(ren);
  }
  return drawn;
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullSilhouetteMapper::DrawBlended(vtkRenderer* ren)
{
  this->DeferArmed = false; // (the opaque pass is over; this draw is not the hull's own)
  if (this->Route != 1 || ren->GetSelector() || !this->HullActor || !this->HullMapper ||
    !this->HullActor->GetVisibility())
  {
    return false;
  }
  vtkBEFiberHullMapper* source = this->SelectHullMapper();
  if (!source)
  {
    return false;
  }
  // The hull actor's look on an OpenGL actor of our own (mappers need one; ParaView's LOD
  // actor draws through a private one too). Its property is not rendered: that would set
  // the face culling this pass chooses itself.
  // Nothing translucent may have been drawn this frame: then depth peeling ran and may be
  // calling this from inside its own passes.
  {
    vtkPropCollection* props = ren->GetViewProps();
    vtkCollectionSimpleIterator it;
    props->InitTraversal(it);
    for (vtkProp* p = props->GetNextProp(it); p; p = props->GetNextProp(it))
    {
      if (p->GetVisibility() && p->HasTranslucentPolygonalGeometry())
      {
        return false;
      }
    }
  }
  vtkActor* actor = this->BlendActor;
  actor->SetProperty(this->HullActor->GetProperty());
  actor->SetShaderProperty(this->HullActor->GetShaderProperty());
  actor->SetPropertyKeys(this->HullActor->GetPropertyKeys());
  vtkNew<vtkMatrix4x4> placement;
  this->FollowPlacement(actor, placement);
  vtkProperty* prop = this->HullActor->GetProperty();
  const bool timing = SilhouetteTiming();
  const auto t0 = Mark(timing);

  vtkOpenGLRenderWindow* win = static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow());
  vtkOpenGLState* ostate = win->GetState();
  vtkOpenGLState::ScopedglDepthMask depthMask(ostate);
  vtkOpenGLState::ScopedglDepthFunc depthFunc(ostate);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(ostate);
  vtkOpenGLState::ScopedglEnableDisable depthTest(ostate, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(ostate, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable cull(ostate, GL_CULL_FACE);
  GLint cullMode = GL_BACK;
  ostate->vtkglGetIntegerv(GL_CULL_FACE_MODE, &cullMode);
  ostate->vtkglEnable(GL_DEPTH_TEST);
  ostate->vtkglDepthFunc(GL_LEQUAL);
  ostate->vtkglDepthMask(GL_FALSE);
  ostate->vtkglEnable(GL_BLEND);
  ostate->vtkglBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  ostate->vtkglEnable(GL_CULL_FACE);
  vtkOpenGLState::ScopedglScissor scissor(ostate);
  vtkOpenGLState::ScopedglEnableDisable scissorTest(ostate, GL_SCISSOR_TEST);
  if (source->GetCutawayMode() == vtkBEFiberHullMapper::VIEW_CENTER &&
    !source->BackFacesCanBeTranslucent()) // (no partly transparent intersection marking)
  {
    // Only the view-centre circle (its soft edge included) holds partly transparent
    // fragments: scissor to its square, in the current framebuffer's pixels.
    double center[2];
    double radius;
    double offset[2];
    source->ViewCenterCircle(ren, center, radius, offset);
    const double r = radius * (1.0 + source->GetCutawaySmoothness()) + 2.0;
    int glvp[4];
    ostate->vtkglGetIntegerv(GL_VIEWPORT, glvp);
    int box[4];
    for (int k = 0; k < 2; ++k)
    {
      const double c = center[k] - offset[k];
      const int lo = std::max(glvp[k], static_cast<int>(std::floor(c - r)));
      const int hi = std::min(glvp[k] + glvp[k + 2], static_cast<int>(std::ceil(c + r)));
      box[k] = lo;
      box[k + 2] = std::max(0, hi - lo);
    }
    ostate->vtkglEnable(GL_SCISSOR_TEST);
    ostate->vtkglScissor(box[0], box[1], box[2], box[3]);
  }
  source->SetRenderLayer(vtkBEFiberHullMapper::TRANSLUCENT_ONLY);
  // back to front: the inner wall (back faces; front faces of an inward-wound or mirrored
  // hull) where it can be partly transparent, then the outer wall
  // (and neither wall the property culls)
  const bool flip = source->OuterWallBackFacing(actor);
  if (source->BackFacesCanBeTranslucent() &&
    !(flip ? prop->GetFrontfaceCulling() : prop->GetBackfaceCulling()))
  {
    ostate->vtkglCullFace(flip ? GL_BACK : GL_FRONT);
    source->Render(ren, actor);
  }
  if (!(flip ? prop->GetBackfaceCulling() : prop->GetFrontfaceCulling()))
  {
    ostate->vtkglCullFace(flip ? GL_FRONT : GL_BACK);
    source->Render(ren, actor);
  }
  ostate->vtkglCullFace(static_cast<unsigned int>(cullMode));
  source->SetRenderLayer(vtkBEFiberHullMapper::OPAQUE_ONLY);
  if (timing)
  {
    const auto t1 = Mark(true);
    std::fprintf(stderr, "[beSilhouette] blended pass (mode %d) %.3f ms\n", source->GetCutawayMode(),
      std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullSilhouetteMapper::TargetSize(vtkRenderer* ren, int& w, int& h)
{
  int x0, y0;
  ren->GetTiledSizeAndOrigin(&w, &h, &x0, &y0);
  return w >= 1 && h >= 1;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::EnsureTarget(vtkOpenGLRenderWindow* win,
  vtkOpenGLFramebufferObject*& fbo, vtkTextureObject*& depth, vtkTextureObject** color, int w,
  int h)
{
  if (!fbo)
  {
    fbo = vtkOpenGLFramebufferObject::New();
    depth = vtkTextureObject::New();
  }
  if (color && !*color)
  {
    *color = vtkTextureObject::New();
  }
  fbo->SetContext(win);
  depth->SetContext(win);
  if (color)
  {
    (*color)->SetContext(win);
  }
  auto stale = [w, h](vtkTextureObject* t) {
    return t->GetWidth() != static_cast<unsigned int>(w) ||
      t->GetHeight() != static_cast<unsigned int>(h) || !t->GetHandle();
  };
  if (!stale(depth) && !(color && stale(*color)))
  {
    return;
  }
  for (vtkTextureObject* t : { depth, color ? *color : nullptr })
  {
    if (t)
    {
      t->SetWrapS(vtkTextureObject::ClampToEdge);
      t->SetWrapT(vtkTextureObject::ClampToEdge);
      t->SetMinificationFilter(vtkTextureObject::Nearest);
      t->SetMagnificationFilter(vtkTextureObject::Nearest);
    }
  }
  depth->AllocateDepth(w, h, vtkTextureObject::Float32);
  if (color)
  {
    (*color)->Allocate2D(w, h, 4, VTK_UNSIGNED_CHAR);
  }
  vtkOpenGLState* ostate = win->GetState();
  ostate->PushFramebufferBindings();
  fbo->Bind();
  fbo->AddDepthAttachment(depth);
  if (color)
  {
    fbo->AddColorAttachment(0, *color);
  }
  ostate->PopFramebufferBindings();
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullSilhouetteMapper::PlainFramebuffer(vtkOpenGLState* ostate)
{
  GLint samples = 0;
  ostate->vtkglGetIntegerv(GL_SAMPLES, &samples);
  GLint second = GL_NONE;
  glGetIntegerv(GL_DRAW_BUFFER1, &second);
  if (samples > 1 || second != GL_NONE)
  {
    return false;
  }
  GLint fbo = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo);
  GLint first = GL_NONE;
  glGetIntegerv(GL_DRAW_BUFFER0, &first);
  if (fbo == 0 || first < GL_COLOR_ATTACHMENT0 || first > GL_COLOR_ATTACHMENT15)
  {
    return true; // the window's own buffer (8-bit), or no color written at all
  }
  GLint type = GL_NONE;
  glGetFramebufferAttachmentParameteriv(
    GL_DRAW_FRAMEBUFFER, first, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &type);
  if (type == GL_NONE)
  {
    return true;
  }
  GLint red = 0;
  GLint component = GL_UNSIGNED_NORMALIZED;
  glGetFramebufferAttachmentParameteriv(
    GL_DRAW_FRAMEBUFFER, first, GL_FRAMEBUFFER_ATTACHMENT_RED_SIZE, &red);
  glGetFramebufferAttachmentParameteriv(
    GL_DRAW_FRAMEBUFFER, first, GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &component);
  return red <= 8 && component == GL_UNSIGNED_NORMALIZED;
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullSilhouetteMapper::RenderDeferred(
  vtkRenderer* ren, vtkActor* act, vtkBEFiberHullMapper* mapper)
{
  if (!this->DeferArmed || ren->GetSelector() || this->Width <= 0.0 ||
    (mapper != this->HullMapper && mapper != this->HullLODMapper))
  {
    return false;
  }
  this->DeferArmed = false;
  if (act->IsRenderingTranslucentPolygonalGeometry())
  {
    return false; // (PrepareFrame saw an opaque hull; not this draw)
  }
  vtkDataObject* data = mapper->GetInputDataObject(0, 0);
  int w, h;
  if (!data || !TargetSize(ren, w, h))
  {
    return false;
  }
  vtkOpenGLRenderWindow* win = static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow());
  vtkOpenGLState* ostate = win->GetState();
  EnsureTarget(win, this->DeferFramebuffer, this->DeferDepth, &this->DeferColor, w, h);

  const bool timing = SilhouetteTiming();
  const auto t0 = Mark(timing);

  // The hull's pixel rectangle; the edge pass reads the depth up to the line width (plus a
  // pixel) beyond it, so the hull's image is cleared and drawn that much larger.
  int x0, y0;
  ren->GetTiledSizeAndOrigin(&w, &h, &x0, &y0);
  vtkNew<vtkMatrix4x4> placement;
  this->HullActor->GetMatrix(placement);
  int rect[4] = { x0, y0, w, h };
  this->ScreenRectangle(ren, data, mapper, placement, this->Width + 2.0, rect);
  int dx0, dy0, dx1, dy1;
  this->GrownBox(rect, x0, y0, w, h, dx0, dy0, dx1, dy1);
  {
    // the hull's opaque draw, exactly as VTK would do it into the window (same actor, same
    // state: blending, face culling), only into the offscreen image
    ostate->PushFramebufferBindings();
    this->DeferFramebuffer->Bind();
    this->DeferFramebuffer->ActivateDrawBuffer(0);
    this->DeferFramebuffer->ActivateReadBuffer(0);
    vtkOpenGLState::ScopedglViewport viewport(ostate);
    vtkOpenGLState::ScopedglScissor scissor(ostate);
    vtkOpenGLState::ScopedglClearColor clearColor(ostate);
    vtkOpenGLState::ScopedglDepthMask depthMask(ostate);
    vtkOpenGLState::ScopedglColorMask colorMask(ostate);
    vtkOpenGLState::ScopedglEnableDisable scissorTest(ostate, GL_SCISSOR_TEST);
    ostate->vtkglViewport(0, 0, w, h);
    ostate->vtkglEnable(GL_SCISSOR_TEST);
    ostate->vtkglScissor(dx0, dy0, std::max(0, dx1 - dx0), std::max(0, dy1 - dy0));
    GLboolean mask[4];
    glGetBooleanv(GL_COLOR_WRITEMASK, mask); // (the pass's own; the draw keeps it)
    ostate->vtkglDepthMask(GL_TRUE);
    ostate->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    ostate->vtkglClearColor(0.0, 0.0, 0.0, 0.0);
    ostate->vtkglClearDepth(1.0);
    ostate->vtkglClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    ostate->vtkglColorMask(mask[0], mask[1], mask[2], mask[3]);
    mapper->RenderDirect(ren, act);
    ostate->PopFramebufferBindings();
  }
  const auto t1 = Mark(timing);
  const bool ok = this->EdgePass(ren, this->DeferDepth, this->DeferColor, rect);
  this->Pass = ok ? 2 : 0;
  if (timing)
  {
    const auto t2 = Mark(true);
    std::fprintf(stderr, "[beSilhouette] hull draw %.3f ms, composite and edge pass %.3f ms\n",
      std::chrono::duration<double, std::milli>(t1 - t0).count(),
      std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  if (!ok)
  {
    mapper->RenderDirect(ren, act); // (the shader did not compile: at least the hull)
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::SetFarDepth(vtkTextureObject* t)
{
  for (vtkBEFiberHullMapper* m : { this->HullMapper, this->HullLODMapper,
         this->DepthMapper.Get(), this->DepthLODMapper.Get(), this->OwnMapper.Get(),
         this->OwnLODMapper.Get() })
  {
    if (m)
    {
      m->SetFarDepth(t);
    }
  }
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::DepthOnlyPass(vtkRenderer* ren,
  vtkOpenGLFramebufferObject* fbo, int w, int h, const int box[4], unsigned int depthFunc,
  double clearDepth, unsigned int cullFace, vtkBEFiberHullMapper* mapper)
{
  // With no color buffer bound and color writes off, the rasterizer needs none of the
  // shading (on llvmpipe the shader variant drops it), only the cutaways' discards.
  vtkOpenGLState* ostate = static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow())->GetState();
  ostate->PushFramebufferBindings();
  fbo->Bind();
  fbo->DeactivateDrawBuffers();
  fbo->DeactivateReadBuffer();
  {
    vtkOpenGLState::ScopedglViewport viewport(ostate);
    vtkOpenGLState::ScopedglScissor scissor(ostate);
    vtkOpenGLState::ScopedglDepthMask depthMask(ostate);
    vtkOpenGLState::ScopedglColorMask colorMask(ostate);
    vtkOpenGLState::ScopedglDepthFunc func(ostate);
    vtkOpenGLState::ScopedglEnableDisable depthTest(ostate, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglEnableDisable blend(ostate, GL_BLEND);
    vtkOpenGLState::ScopedglEnableDisable scissorTest(ostate, GL_SCISSOR_TEST);
    vtkOpenGLState::ScopedglEnableDisable cull(ostate, GL_CULL_FACE);
    GLint cullMode = GL_BACK;
    ostate->vtkglGetIntegerv(GL_CULL_FACE_MODE, &cullMode);
    ostate->vtkglViewport(0, 0, w, h);
    ostate->vtkglEnable(GL_SCISSOR_TEST);
    ostate->vtkglScissor(
      box[0], box[1], std::max(0, box[2] - box[0]), std::max(0, box[3] - box[1]));
    ostate->vtkglDepthMask(GL_TRUE);
    ostate->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    ostate->vtkglEnable(GL_DEPTH_TEST);
    ostate->vtkglDepthFunc(depthFunc);
    ostate->vtkglDisable(GL_BLEND);
    if (cullFace)
    {
      ostate->vtkglEnable(GL_CULL_FACE);
      ostate->vtkglCullFace(cullFace);
    }
    else
    {
      ostate->vtkglDisable(GL_CULL_FACE);
    }
    ostate->vtkglClearDepth(clearDepth);
    ostate->vtkglClear(GL_DEPTH_BUFFER_BIT);
    ostate->vtkglClearDepth(1.0);
    mapper->Render(ren, this->DepthActor);
    ostate->vtkglCullFace(static_cast<unsigned int>(cullMode));
  }
  ostate->PopFramebufferBindings();
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::PrepareSelection(vtkRenderer* ren, vtkBEFiberHullMapper* mapper)
{
  if (mapper != this->HullMapper && mapper != this->HullLODMapper)
  {
    return;
  }
  this->SetFarDepth(nullptr);
  this->RenderFarWall(ren, mapper);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::RenderFarWall(
  vtkRenderer* ren, vtkBEFiberHullMapper* source)
{
  if (!source->CutsFolds() || !this->Ordered)
  {
    return; // (after the hull's actor it would come a frame late)
  }
  const bool lod = source == this->HullLODMapper;
  vtkBEFiberHullMapper* far = lod ? this->FarLODMapper.Get() : this->FarMapper.Get();
  // (the whole hull only where this rank has a piece: the block display attributes are the
  // source's, keyed by its own blocks)
  vtkDataObject* data = !this->Distributed ? nullptr : (lod ? this->WholeHullLOD : this->WholeHull);
  if (!data)
  {
    data = source->GetInputDataObject(0, 0);
  }
  int w, h, x0, y0;
  if (!data || !TargetSize(ren, w, h))
  {
    return;
  }
  ren->GetTiledSizeAndOrigin(&w, &h, &x0, &y0);
  if (far->GetInputDataObject(0, 0) != data)
  {
    far->SetInputDataObject(data);
  }
  if (far->GetCompositeDataDisplayAttributes() != source->GetCompositeDataDisplayAttributes())
  {
    far->SetCompositeDataDisplayAttributes(source->GetCompositeDataDisplayAttributes());
  }
  // the raw depth, as the hull's shader compares it (gl_FragCoord.z): no coincident-topology
  // offset (VTK adds the global one to the mapper's relative one)
  double factor, units;
  vtkMapper::GetResolveCoincidentTopologyPolygonOffsetParameters(factor, units);
  far->SetRelativeCoincidentTopologyPolygonOffsetParameters(-factor, -units);
  vtkNew<vtkMatrix4x4> placement;
  this->FollowPlacement(this->DepthActor, placement);
  vtkOpenGLRenderWindow* win = static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow());
  vtkOpenGLState* ostate = win->GetState();
  EnsureTarget(win, this->FarFramebuffer, this->FarTexture, nullptr, w, h);
  int rect[4] = { x0, y0, w, h };
  this->ScreenRectangle(ren, data, far, placement, 2.0, rect);
  // (texture pixels, x0 y0 x1 y1:) the hull's rectangle, for the view-centre cut only the
  // circle's square: the hull's shader reads the far depth only where a cut reaches
  int box[4] = { rect[0] - x0, rect[1] - y0, rect[0] - x0 + rect[2], rect[1] - y0 + rect[3] };
  if (source->GetCutawayMode() == vtkBEFiberHullMapper::VIEW_CENTER)
  {
    double center[2];
    double radius;
    double offset[2];
    source->ViewCenterCircle(ren, center, radius, offset);
    int glvp[4];
    ostate->vtkglGetIntegerv(GL_VIEWPORT, glvp); // (offset is for this viewport)
    const double r = radius * (1.0 + source->GetCutawaySmoothness()) + 2.0;
    for (int k = 0; k < 2; ++k)
    {
      const double c = center[k] - offset[k] - glvp[k];
      box[k] = std::max(box[k], static_cast<int>(std::floor(c - r)));
      box[k + 2] = std::min(box[k + 2], static_cast<int>(std::ceil(c + r)));
    }
  }
  // the farthest back face wins (cleared to the near plane): the far wall is the inner side
  // of the hull's far half, a back face on a closed hull; culling the front faces halves the
  // pass
  const bool timing = SilhouetteTiming();
  const auto t0 = Mark(timing);
  // (the outer wall's faces culled: the front faces, or the back ones of an inward-wound
  // or mirrored hull)
  const unsigned int outer = far->OuterWallBackFacing(this->DepthActor) ? GL_BACK : GL_FRONT;
  this->DepthOnlyPass(ren, this->FarFramebuffer, w, h, box, GL_GREATER, 0.0, outer, far);
  if (timing)
  {
    const auto t1 = Mark(true);
    std::fprintf(stderr, "[beSilhouette] far-wall pass %.3f ms\n",
      std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  this->SetFarDepth(this->FarTexture);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::Render(vtkRenderer* ren, vtkActor* vtkNotUsed(act))
{
  if (ren->GetSelector() || !this->HullActor || !this->HullMapper ||
    !this->HullActor->GetVisibility())
  {
    return;
  }
  vtkBEFiberHullMapper* source = this->SelectHullMapper();
  if (!source)
  {
    return;
  }
  this->RenderFarWall(ren, source);
  if (this->DeferArmed || this->Width <= 0.0)
  {
    return; // (armed: the hull's own draw brings the silhouettes along)
  }
  const bool lod = source == this->HullLODMapper;
  vtkBEFiberHullMapper* depth = lod ? this->DepthLODMapper.Get() : this->DepthMapper.Get();
  vtkDataObject* data = !this->Distributed ? nullptr : (lod ? this->WholeHullLOD : this->WholeHull);
  if (!data)
  {
    data = source->GetInputDataObject(0, 0);
  }
  if (!data)
  {
    return;
  }
  if (depth->GetInputDataObject(0, 0) != data)
  {
    depth->SetInputDataObject(data);
  }
  depth->CopyHullSettings(source);
  if (depth->GetCompositeDataDisplayAttributes() != source->GetCompositeDataDisplayAttributes())
  {
    depth->SetCompositeDataDisplayAttributes(source->GetCompositeDataDisplayAttributes());
  }
  vtkNew<vtkMatrix4x4> placement;
  this->FollowPlacement(this->DepthActor, placement);

  vtkOpenGLRenderWindow* win = static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow());
  vtkOpenGLState* ostate = win->GetState();
  int w, h, x0, y0;
  if (!TargetSize(ren, w, h))
  {
    return;
  }
  ren->GetTiledSizeAndOrigin(&w, &h, &x0, &y0);
  EnsureTarget(win, this->Framebuffer, this->DepthTexture, nullptr, w, h);

  const bool timing = SilhouetteTiming();
  const auto t0 = Mark(timing);

  // Only the hull's screen rectangle (plus the line width) can hold a silhouette: the edge
  // pass covers that, and reads the depth texture up to the line width (plus a pixel) beyond
  // it, so the depth pass clears and draws that much more (in texture pixels).
  int rect[4] = { x0, y0, w, h };
  this->ScreenRectangle(ren, data, depth, placement, this->Width + 2.0, rect);
  int dx0, dy0, dx1, dy1;
  this->GrownBox(rect, x0, y0, w, h, dx0, dy0, dx1, dy1);

  // 1. the hull's depth, cutaways applied, into a depth-only framebuffer
  const int box[4] = { dx0, dy0, dx1, dy1 };
  this->DepthOnlyPass(ren, this->Framebuffer, w, h, box, GL_LEQUAL, 1.0, 0, depth);
  // 1b. split across ranks: this rank's own piece too, so that each line is drawn by the
  // rank that holds the surface it belongs to (the nearer side of the depth jump). Every rank
  // finds the same lines in the whole hull's depth; drawn by all, a line would come with each
  // rank's image, and where the ranks' images are blended in visibility order without depth
  // (ordered compositing, for translucent geometry) a line from a rank in front covered what
  // another rank draws nearer (fibers in front of the hull).
  vtkTextureObject* own = nullptr;
  vtkDataObject* piece = source->GetInputDataObject(0, 0);
  if (data != piece)
  {
    vtkBEFiberHullMapper* ownMapper = lod ? this->OwnLODMapper.Get() : this->OwnMapper.Get();
    if (ownMapper->GetInputDataObject(0, 0) != piece)
    {
      ownMapper->SetInputDataObject(piece);
    }
    ownMapper->CopyHullSettings(source);
    ownMapper->SetOrientationData(data);
    if (ownMapper->GetCompositeDataDisplayAttributes() != source->GetCompositeDataDisplayAttributes())
    {
      ownMapper->SetCompositeDataDisplayAttributes(source->GetCompositeDataDisplayAttributes());
    }
    EnsureTarget(win, this->OwnFramebuffer, this->OwnTexture, nullptr, w, h);
    if (piece)
    {
      this->DepthOnlyPass(ren, this->OwnFramebuffer, w, h, box, GL_LEQUAL, 1.0, 0, ownMapper);
    }
    else
    {
      // (no piece here: nothing of the hull is this rank's; cleared to the background)
      ostate->PushFramebufferBindings();
      this->OwnFramebuffer->Bind();
      vtkOpenGLState::ScopedglDepthMask depthMask(ostate);
      vtkOpenGLState::ScopedglEnableDisable scissorTest(ostate, GL_SCISSOR_TEST);
      ostate->vtkglDisable(GL_SCISSOR_TEST);
      ostate->vtkglDepthMask(GL_TRUE);
      ostate->vtkglClearDepth(1.0);
      ostate->vtkglClear(GL_DEPTH_BUFFER_BIT);
      ostate->PopFramebufferBindings();
    }
    own = this->OwnTexture;
  }

  const auto t1 = Mark(timing);
  // 2. the edge pass over the hull's rectangle
  if (this->EdgePass(ren, this->DepthTexture, nullptr, rect, own))
  {
    this->Pass = 1;
  }
  if (timing)
  {
    const auto t2 = Mark(true);
    std::fprintf(stderr, "[beSilhouette] depth pass %.3f ms, edge pass %.3f ms\n",
      std::chrono::duration<double, std::milli>(t1 - t0).count(),
      std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullSilhouetteMapper::EdgePass(vtkRenderer* ren, vtkTextureObject* depthTex,
  vtkTextureObject* colorTex, const int rect[4], vtkTextureObject* ownTex)
{
  vtkOpenGLRenderWindow* win = static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow());
  vtkOpenGLState* ostate = win->GetState();
  if (!this->Quad)
  {
    this->Quad.reset(new vtkOpenGLQuadHelper(win, nullptr, vtkBEFiberHullSilhouetteFS, ""));
  }
  else
  {
    win->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
  }
  vtkShaderProgram* prog = this->Quad->Program;
  if (!prog)
  {
    vtkErrorMacro("the silhouette shader did not compile");
    return false;
  }
  depthTex->Activate();
  prog->SetUniformi("beDepth", depthTex->GetTextureUnit());
  if (colorTex)
  {
    colorTex->Activate();
  }
  // (without the hull's image the color sampler is not read; it gets a valid unit)
  prog->SetUniformi(
    "beHullColor", colorTex ? colorTex->GetTextureUnit() : depthTex->GetTextureUnit());
  prog->SetUniformi("beComposite", colorTex ? 1 : 0);
  if (ownTex)
  {
    ownTex->Activate();
  }
  prog->SetUniformi("beOwnDepth", ownTex ? ownTex->GetTextureUnit() : depthTex->GetTextureUnit());
  prog->SetUniformi("beOwnOn", ownTex ? 1 : 0);
  prog->SetUniformf("beWidth", static_cast<float>(this->Width));
  float color[3] = { static_cast<float>(this->Color[0]), static_cast<float>(this->Color[1]),
    static_cast<float>(this->Color[2]) };
  prog->SetUniform3f("beColor", color);
  vtkCamera* cam = ren->GetActiveCamera();
  double range[2];
  cam->GetClippingRange(range);
  prog->SetUniformf("beNear", static_cast<float>(range[0]));
  prog->SetUniformf("beFar", static_cast<float>(range[1]));
  prog->SetUniformi("beParallel", cam->GetParallelProjection() ? 1 : 0);
  prog->SetUniformf("beThreshold", static_cast<float>(this->DepthThreshold));
  {
    vtkOpenGLState::ScopedglDepthMask depthMask(ostate);
    vtkOpenGLState::ScopedglDepthFunc depthFunc(ostate);
    vtkOpenGLState::ScopedglEnableDisable depthTest(ostate, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglEnableDisable blend(ostate, GL_BLEND);
    vtkOpenGLState::ScopedglScissor scissor(ostate);
    vtkOpenGLState::ScopedglEnableDisable scissorTest(ostate, GL_SCISSOR_TEST);
    ostate->vtkglEnable(GL_SCISSOR_TEST);
    ostate->vtkglScissor(rect[0], rect[1], rect[2], rect[3]);
    ostate->vtkglEnable(GL_DEPTH_TEST);
    ostate->vtkglDepthMask(GL_TRUE);
    ostate->vtkglDepthFunc(GL_LEQUAL);
    ostate->vtkglDisable(GL_BLEND);
    this->Quad->Render();
  }
  if (colorTex)
  {
    colorTex->Deactivate();
  }
  if (ownTex)
  {
    ownTex->Deactivate();
  }
  depthTex->Deactivate();
  return true;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::ScreenRectangle(vtkRenderer* ren, vtkDataObject* data,
  vtkMapper* hull, vtkMatrix4x4* placement, double pad, int rect[4])
{
  vtkMatrix4x4* wcvc;
  vtkMatrix3x3* norms;
  vtkMatrix4x4* vcdc;
  vtkMatrix4x4* wcdc;
  static_cast<vtkOpenGLCamera*>(ren->GetActiveCamera())->GetKeyMatrices(ren, wcvc, norms, vcdc, wcdc);
  // clip = M * (x, y, z, 1) for data points: VTK's key matrices are transposed (display =
  // point * WCDC), the actor's placement is not
  double m[4][4];
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      double v = 0.0;
      for (int k = 0; k < 4; ++k)
      {
        v += wcdc->GetElement(k, r) * placement->GetElement(k, c);
      }
      m[r][c] = v;
    }
  }
  double lo[2] = { 1e300, 1e300 };
  double hi[2] = { -1e300, -1e300 };
  bool behind = false;
  auto add = [&](double x, double y, double z) {
    const double cw = m[3][0] * x + m[3][1] * y + m[3][2] * z + m[3][3];
    if (cw <= 1e-9)
    {
      behind = true;
      return;
    }
    // (clamped: a point just in front of the eye projects far outside, and the pixel
    // arithmetic below must not overflow)
    const double cx = std::max(-2.0, std::min(2.0, (m[0][0] * x + m[0][1] * y + m[0][2] * z + m[0][3]) / cw));
    const double cy = std::max(-2.0, std::min(2.0, (m[1][0] * x + m[1][1] * y + m[1][2] * z + m[1][3]) / cw));
    lo[0] = std::min(lo[0], cx);
    hi[0] = std::max(hi[0], cx);
    lo[1] = std::min(lo[1], cy);
    hi[1] = std::max(hi[1], cy);
  };

  // The projected points bound every triangle's pixels (all in front of the eye); that is
  // tighter than the projected bounding box, whose corners lie off the surface. Above this
  // many points (a few ms per frame) the box's eight corners serve instead.
  constexpr vtkIdType maxPoints = 500000;
  const std::vector<vtkPointSet*> sets = vtkBEDataLeaves<vtkPointSet>(data);
  vtkIdType total = 0;
  for (vtkPointSet* ps : sets)
  {
    total += ps->GetNumberOfPoints();
  }
  if (!sets.empty() && total <= maxPoints)
  {
    for (vtkPointSet* ps : sets)
    {
      vtkPoints* pts = ps->GetPoints();
      const vtkIdType n = pts ? pts->GetNumberOfPoints() : 0;
      for (vtkIdType i = 0; i < n && !behind; ++i)
      {
        double p[3];
        pts->GetPoint(i, p);
        add(p[0], p[1], p[2]);
      }
    }
  }
  else
  {
    double b[6];
    hull->GetBounds(b);
    if (!(b[1] >= b[0]))
    {
      return;
    }
    for (int c = 0; c < 8 && !behind; ++c)
    {
      add(b[c & 1], b[2 + ((c >> 1) & 1)], b[4 + ((c >> 2) & 1)]);
    }
  }
  if (behind || !(hi[0] >= lo[0]))
  {
    return; // a point behind the eye (or nothing to draw): keep the whole viewport
  }
  const int x0 = rect[0];
  const int y0 = rect[1];
  const int w = rect[2];
  const int h = rect[3];
  const int rx0 = std::max(x0, static_cast<int>(std::floor(x0 + 0.5 * (lo[0] + 1.0) * w - pad)));
  const int ry0 = std::max(y0, static_cast<int>(std::floor(y0 + 0.5 * (lo[1] + 1.0) * h - pad)));
  const int rx1 = std::min(x0 + w, static_cast<int>(std::ceil(x0 + 0.5 * (hi[0] + 1.0) * w + pad)));
  const int ry1 = std::min(y0 + h, static_cast<int>(std::ceil(y0 + 0.5 * (hi[1] + 1.0) * h + pad)));
  rect[0] = rx0;
  rect[1] = ry0;
  rect[2] = std::max(0, rx1 - rx0);
  rect[3] = std::max(0, ry1 - ry0);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullSilhouetteMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Width: " << this->Width << "\n";
  os << indent << "Color: " << this->Color[0] << " " << this->Color[1] << " " << this->Color[2]
     << "\n";
  os << indent << "DepthThreshold: " << this->DepthThreshold << "\n";
}
