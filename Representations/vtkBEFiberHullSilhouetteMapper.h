/**
 * @class vtkBEFiberHullSilhouetteMapper
 * @brief Screen-space silhouettes of a fiber hull from neighbouring depth values.
 *
 * A representation cannot add render passes to a ParaView 5.11 view, so the silhouettes are
 * drawn by this mapper of a second, opaque, non-pickable actor. On each render it
 *  1. draws the hull (the data and cutaway settings of the hull's own vtkBEFiberHullMapper,
 *     full resolution or LOD as the hull actor uses) into a depth texture of the viewport's
 *     size, cutaways applied, so the rims of cuts have edges too;
 *  2. draws one pass over the hull's screen rectangle (the bounds of its projected points,
 *     grown by the line width; Shaders/vtkBEFiberHullSilhouetteFS.glsl) that marks pixels
 *     where the linearised depth jumps (against the background or by more than
 *     DepthThreshold relative to a neighbour up to Width pixels away) in Color, writing the
 *     nearer depth, so fibers in front of the hull hide the line and fibers behind do not.
 * With the hull split across rendering ranks, step 1 draws the whole hull (every rank finds
 * the same lines) and then this rank's piece alone; step 2 keeps the lines whose nearer side
 * lies on that piece, so each line comes with one rank's image (ordered compositing blends
 * the ranks' images without depth).
 * Both passes are scissored to that rectangle (the depth pass a line width more, for the
 * edge pass's neighbours).
 * Nothing is drawn during hardware selection or with Width 0. Width, Color and DepthThreshold
 * are uniforms.
 */
#ifndef vtkBEFiberHullSilhouetteMapper_h
#define vtkBEFiberHullSilhouetteMapper_h

#include "BundleExplorerRepresentationsModule.h" // for export macro
#include "vtkMapper.h"
#include "vtkNew.h" // for vtkNew
#include "vtkSmartPointer.h" // for vtkSmartPointer

#include <memory> // for std::unique_ptr

class vtkActor;
class vtkDataObject;
class vtkBEFiberHullMapper;
class vtkMatrix4x4;
class vtkOpenGLFramebufferObject;
class vtkOpenGLFXAAFilter;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkOpenGLState;
class vtkPVLODActor;
class vtkTextureObject;

class BUNDLEEXPLORERREPRESENTATIONS_EXPORT vtkBEFiberHullSilhouetteMapper : public vtkMapper
{
public:
  static vtkBEFiberHullSilhouetteMapper* New();
  vtkTypeMacro(vtkBEFiberHullSilhouetteMapper, vtkMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The hull actor and its two mappers whose data and settings are followed (not owned:
  /// the representation owns all three and outlives this mapper's use).
  void SetHull(vtkPVLODActor* actor, vtkBEFiberHullMapper* mapper, vtkBEFiberHullMapper* lod);

  /// The whole hull (every rank's piece), full resolution and LOD, as the representation had
  /// it delivered to every rendering process; drawn into the depth texture instead of this
  /// rank's piece when set. Not owned.
  void SetWholeHull(vtkDataObject* full, vtkDataObject* lod)
  {
    this->WholeHull = full;
    this->WholeHullLOD = lod;
  }

  ///@{
  /// Line width in pixels, 0 (off) to 10. Default 1.5.
  void SetWidth(double w) { this->Width = w < 0.0 ? 0.0 : (w > 10.0 ? 10.0 : w); }
  double GetWidth() const { return this->Width; }
  ///@}

  ///@{
  /// Line color. Default black.
  void SetColor(double r, double g, double b)
  {
    this->Color[0] = r;
    this->Color[1] = g;
    this->Color[2] = b;
  }
  const double* GetColor() const { return this->Color; }
  ///@}

  ///@{
  /// Relative depth jump per pixel that counts as an edge inside the hull (folds, cut rims).
  /// Default 0.02.
  void SetDepthThreshold(double t) { this->DepthThreshold = t > 1e-6 ? t : 1e-6; }
  double GetDepthThreshold() const { return this->DepthThreshold; }
  ///@}

  ///@{
  /// How a partly transparent hull is drawn (ParaView's depth peeling is the general route):
  /// - blended route: when the hull is the only thing in the renderer that needs
  ///   transparency (no other translucent prop, no volume, no other Fiber Hull needing it),
  ///   its own opacity and colors are opaque, it is not split across ranks, and this
  ///   mapper's actor comes before the hull's in the renderer: the hull stays in the opaque
  ///   pass with only its opaque fragments, and RenderBlended() blends the partly
  ///   transparent ones over the finished opaque image, inner wall then outer wall;
  /// - otherwise the hull actor goes to the translucent pass (depth peeling), every
  ///   fragment drawn there.
  /// PrepareFrame decides (called by vtkBEFiberHullOverlayActor in the opaque stage, before
  /// the hull actor renders). AlwaysDepthPeel forces the second route; Distributed (the
  /// hull is split across rendering ranks) too.
  /// On the blended route PrepareFrame also holds back the renderer's FXAA (VTK runs it
  /// before the volumetric pass, where RenderBlended draws), and RenderBlended runs it after
  /// the blended fragments, with the renderer's FXAA options.
  void PrepareFrame(vtkRenderer* ren, vtkActor* self);
  bool RenderBlended(vtkRenderer* ren);
  void SetAlwaysDepthPeel(bool on) { this->AlwaysDepthPeel = on; }
  bool GetAlwaysDepthPeel() const { return this->AlwaysDepthPeel; }
  void SetDistributed(bool on) { this->Distributed = on; }
  /// 0: the hull is opaque, 1: the last frame blended it (blended route), 2: depth peeling.
  int GetTranslucencyRoute() const { return this->Route; }
  /// How the last frame drew the silhouettes: 0 not at all, 1 with a depth pass of their
  /// own, 2 from the hull's own draw (RenderDeferred).
  int GetSilhouettePass() const { return this->Pass; }
  /// Whether the hull's settings ask for partial opacity (for other hulls' decisions).
  bool HullNeedsTranslucency() const;
  /// The hull actor followed (its bounds are the overlay actor's).
  vtkPVLODActor* GetHullActor() const { return this->HullActor; }
  ///@}

  /// The silhouettes without a second hull draw: when PrepareFrame armed it for this frame
  /// (silhouettes on; the hull opaque: no partly transparent fragments, Opacity 1, not
  /// dithered; not split across ranks; this mapper's actor before the hull's; no selection;
  /// no VTK render pass such as ambient occlusion on the props; a single-sample 8-bit
  /// framebuffer), the hull mapper hands its opaque draw here: the hull is drawn, as VTK
  /// draws it, into an offscreen color and depth image of its screen rectangle, and one pass
  /// over that rectangle writes the hull's pixels (color and depth, depth-tested against
  /// what is drawn) and the silhouettes found in that depth. Returns false (the caller draws
  /// as usual) when not armed; disarms. Setting the environment variable
  /// BE_SILHOUETTE_DEPTH_PASS=1 turns this off (for comparisons): the hull is then drawn a
  /// second time, into a depth image of its own, as on the other routes.
  bool RenderDeferred(vtkRenderer* ren, vtkActor* act, vtkBEFiberHullMapper* mapper);

  /// Before the hull mapper's draw in a hardware-selection render (the overlay actor, not
  /// pickable, takes no part there): the far wall's depth for the view cuts that open folds,
  /// so that a pick through the cut hits what the screen shows.
  void PrepareSelection(vtkRenderer* ren, vtkBEFiberHullMapper* mapper);

  void Render(vtkRenderer* ren, vtkActor* act) override;
  double* GetBounds() override;
  using vtkMapper::GetBounds;
  void ReleaseGraphicsResources(vtkWindow* win) override;
  bool HasOpaqueGeometry() override { return true; }
  bool HasTranslucentPolygonalGeometry() override { return false; }

protected:
  vtkBEFiberHullSilhouetteMapper();
  ~vtkBEFiberHullSilhouetteMapper() override;

  /// The pixel rectangle (x, y, width, height; in: the viewport) that holds the hull on
  /// screen (its projected points, or for very large hulls its projected bounding box),
  /// grown by pad pixels; unchanged when a point is behind the eye.
  void ScreenRectangle(vtkRenderer* ren, vtkDataObject* data, vtkMapper* hull,
    vtkMatrix4x4* placement, double pad, int rect[4]);

  vtkPVLODActor* HullActor = nullptr;
  vtkDataObject* WholeHull = nullptr;
  vtkDataObject* WholeHullLOD = nullptr;
  vtkBEFiberHullMapper* HullMapper = nullptr;
  vtkBEFiberHullMapper* HullLODMapper = nullptr;

  // the hull is drawn again, with these, into the depth texture
  vtkNew<vtkBEFiberHullMapper> DepthMapper;
  vtkNew<vtkBEFiberHullMapper> DepthLODMapper;
  vtkNew<vtkActor> DepthActor;
  // split across ranks: this rank's piece alone, into OwnTexture (which lines are its own)
  vtkNew<vtkBEFiberHullMapper> OwnMapper;
  vtkNew<vtkBEFiberHullMapper> OwnLODMapper;
  vtkOpenGLFramebufferObject* OwnFramebuffer = nullptr;
  vtkTextureObject* OwnTexture = nullptr;
  // and with these, farthest first, into the far-wall depth texture (view cuts on folds)
  vtkNew<vtkBEFiberHullMapper> FarMapper;
  vtkNew<vtkBEFiberHullMapper> FarLODMapper;
  // draws the blended route's translucent fragments with the hull actor's look
  vtkNew<vtkActor> BlendActor;

  /// Gives actor the hull actor's placement (returned in placement).
  void FollowPlacement(vtkActor* actor, vtkMatrix4x4* placement);

  /// The hull mapper the hull actor draws with now (vtkPVLODActor's choice), or null.
  vtkBEFiberHullMapper* SelectHullMapper();

  /// Whether the hull's look allows the blended route: opaque property and colors, surface
  /// representation, no textures, no separate back-face property.
  bool BlendableLook() const;

  /// Whether the bound draw framebuffer is one the offscreen image can stand in for: single
  /// sample, one draw buffer, 8-bit normalized color.
  static bool PlainFramebuffer(vtkOpenGLState* ostate);

  /// The viewport's tiled size (w, h); false when empty.
  static bool TargetSize(vtkRenderer* ren, int& w, int& h);

  /// (Re)allocates a framebuffer for w x h: a float depth texture and, with color given, an
  /// RGBA8 color texture.
  static void EnsureTarget(vtkOpenGLRenderWindow* win, vtkOpenGLFramebufferObject*& fbo,
    vtkTextureObject*& depth, vtkTextureObject** color, int w, int h);

  /// The pass over rect (window pixels) that draws the silhouettes found in depth, and
  /// with color given the hull's own pixels from color and depth; with own given (this
  /// rank's piece's depth, the hull split across ranks) only the lines whose nearer side
  /// lies on this rank's piece.
  bool EdgePass(vtkRenderer* ren, vtkTextureObject* depth, vtkTextureObject* color,
    const int rect[4], vtkTextureObject* own = nullptr);

  /// rect (window pixels) grown by the line width plus a pixel, in the w x h target's pixels
  /// (x0, y0: the viewport's origin), clamped to it.
  void GrownBox(const int rect[4], int x0, int y0, int w, int h, int& bx0, int& by0, int& bx1,
    int& by1) const;

  /// Draws mapper (with DepthActor) into fbo's depth only: viewport (0, 0, w, h), the box
  /// (x0, y0, x1, y1, in its pixels) cleared to clearDepth, then drawn with depthFunc; the
  /// faces cullFace names (GL_FRONT or GL_BACK) culled, none for 0.
  void DepthOnlyPass(vtkRenderer* ren, vtkOpenGLFramebufferObject* fbo, int w, int h,
    const int box[4], unsigned int depthFunc, double clearDepth, unsigned int cullFace,
    vtkBEFiberHullMapper* mapper);

  /// For hulls whose view cut opens folds too (vtkBEFiberHullMapper::CutsFolds): draws the
  /// hull's farthest depth (of its inner wall's faces) into FarTexture and hands it to the hull's mappers for this frame.
  void RenderFarWall(vtkRenderer* ren, vtkBEFiberHullMapper* source);

  /// The four hull mappers that draw with this frame's far-wall depth.
  void SetFarDepth(vtkTextureObject* t);

  vtkOpenGLFramebufferObject* Framebuffer = nullptr;
  vtkTextureObject* DepthTexture = nullptr; // the framebuffer's only attachment
  vtkOpenGLFramebufferObject* FarFramebuffer = nullptr;
  vtkTextureObject* FarTexture = nullptr;
  // the deferred draw's target: the hull's color and depth
  vtkOpenGLFramebufferObject* DeferFramebuffer = nullptr;
  vtkTextureObject* DeferDepth = nullptr;
  vtkTextureObject* DeferColor = nullptr;
  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
  bool DeferArmed = false;
  // the renderer's FXAA, held back for this frame on the blended route (see PrepareFrame)
  bool FXAAHeld = false;
  vtkSmartPointer<vtkOpenGLFXAAFilter> FXAA;
  void RestoreFXAA(vtkRenderer* ren);
  /// RenderBlended's draw; false when nothing was drawn.
  bool DrawBlended(vtkRenderer* ren);
  bool Ordered = false; // this mapper's actor renders before the hull's
  int Pass = 0;

  double Width = 1.5;
  double Color[3] = { 0.0, 0.0, 0.0 };
  double DepthThreshold = 0.02;
  bool AlwaysDepthPeel = false;
  bool Distributed = false;
  int Route = 0;

private:
  vtkBEFiberHullSilhouetteMapper(const vtkBEFiberHullSilhouetteMapper&) = delete;
  void operator=(const vtkBEFiberHullSilhouetteMapper&) = delete;
};

#endif
