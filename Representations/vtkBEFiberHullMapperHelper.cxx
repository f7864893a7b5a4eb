#include "vtkBEFiberHullMapperHelper.h"

#include "vtkBEFiberHullMapper.h"
#include "vtkBEViewMatrices.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkFloatArray.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLActor.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLRenderer.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexBufferObject.h"
#include "vtkOpenGLVertexBufferObjectGroup.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkShader.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"

// GLSL sources, embedded at build time by vtk_encode_string (Shaders/*.glsl).
#include "vtkBEFiberHullFS.h"
#include "vtkBEFiberHullVS.h"

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>

namespace
{
// Overlap value of blocks without the array: the shader skips the marking above 1e19.
constexpr float NoOverlap = 1e20f;

/// The text of a "//BE::name" section of a shader file, up to the next marker.
std::string ShaderSection(const char* source, const std::string& name)
{
  const std::string src(source);
  const std::string marker = "//BE::" + name + "\n";
  std::size_t pos = src.find(marker);
  if (pos == std::string::npos)
  {
    return std::string();
  }
  pos += marker.size();
  const std::size_t end = src.find("//BE::", pos);
  return src.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
}

/// p (world) through the camera's view transform.
void WorldToView(vtkCamera* cam, const double p[3], double out[3])
{
  vtkMatrix4x4* view = cam->GetViewTransformMatrix();
  const double in[4] = { p[0], p[1], p[2], 1.0 };
  double r[4];
  view->MultiplyPoint(in, r);
  out[0] = r[0];
  out[1] = r[1];
  out[2] = r[2];
}
}

//------------------------------------------------------------------------------
vtkStandardNewMacro(vtkBEFiberHullMapperHelper);

//------------------------------------------------------------------------------
vtkBEFiberHullMapperHelper::vtkBEFiberHullMapperHelper() = default;

//------------------------------------------------------------------------------
vtkBEFiberHullMapperHelper::~vtkBEFiberHullMapperHelper() = default;

//------------------------------------------------------------------------------
vtkBEFiberHullMapper* vtkBEFiberHullMapperHelper::GetHullParent()
{
  return static_cast<vtkBEFiberHullMapper*>(this->Parent);
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullMapperHelper::IsHullPrimitive(vtkOpenGLHelper* cellBO)
{
  return this->Parent &&
    (cellBO == &this->Primitives[PrimitiveTris] || cellBO == &this->Primitives[PrimitiveTriStrips]);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapperHelper::ReplaceShaderValues(
  std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* act)
{
  if (!this->IsHullPrimitive(this->LastBoundBO))
  {
    this->Superclass::ReplaceShaderValues(shaders, ren, act);
    return;
  }

  this->GetHullParent()->CountShaderBuild();
  std::string VS = shaders[vtkShader::Vertex]->GetSource();
  std::string FS = shaders[vtkShader::Fragment]->GetSource();

  // The overlap attribute and its varying exist only when uploaded. BE_NORMALVC is decided
  // after VTK's code went in (whether VTK computed a view-space normal).
  std::string defines = "//VTK::System::Dec\n//BE_NORMALVC\n";
  if (this->UploadOverlap)
  {
    defines += "#define BE_OVERLAP\n";
  }
  vtkShaderProgram::Substitute(VS, "//VTK::System::Dec", defines);
  vtkShaderProgram::Substitute(FS, "//VTK::System::Dec", defines);

  // Keep VTK's tags: its code goes in after ours.
  vtkShaderProgram::Substitute(
    VS, "//VTK::Normal::Dec", "//VTK::Normal::Dec\n" + ShaderSection(vtkBEFiberHullVS, "Dec"));
  vtkShaderProgram::Substitute(
    VS, "//VTK::Normal::Impl", "//VTK::Normal::Impl\n" + ShaderSection(vtkBEFiberHullVS, "Impl"));
  vtkShaderProgram::Substitute(
    FS, "//VTK::Normal::Dec", "//VTK::Normal::Dec\n" + ShaderSection(vtkBEFiberHullFS, "Dec"));
  vtkShaderProgram::Substitute(FS, "//VTK::UniformFlow::Impl",
    ShaderSection(vtkBEFiberHullFS, "UniformFlow") + "//VTK::UniformFlow::Impl");
  vtkShaderProgram::Substitute(
    FS, "//VTK::Clip::Impl", "//VTK::Clip::Impl\n" + ShaderSection(vtkBEFiberHullFS, "Clip"));
  vtkShaderProgram::Substitute(FS, "//VTK::Light::Impl",
    ShaderSection(vtkBEFiberHullFS, "Layer") + "//VTK::Light::Impl\n" +
      ShaderSection(vtkBEFiberHullFS, "Light"));
  shaders[vtkShader::Vertex]->SetSource(VS);
  shaders[vtkShader::Fragment]->SetSource(FS);

  this->Superclass::ReplaceShaderValues(shaders, ren, act);

  FS = shaders[vtkShader::Fragment]->GetSource();
  // VTK 9.2 declares its view-space normal in main() as normalVCVSOutput: the interpolated
  // point normals where the data has them, the facet's from derivatives where not (the
  // view-vector cut then uses its own facet normal)
  static const std::regex normalDecl("vec3 normalVCVSOutput\\s*=");
  if (std::regex_search(FS, normalDecl))
  {
    vtkShaderProgram::Substitute(FS, "//BE_NORMALVC", "#define BE_NORMALVC");
    shaders[vtkShader::Fragment]->SetSource(FS);
  }
  if (getenv("BE_DUMP_SHADERS"))
  {
    cerr << "=== hull VS\n"
         << shaders[vtkShader::Vertex]->GetSource() << "\n=== hull FS\n"
         << shaders[vtkShader::Fragment]->GetSource() << endl;
  }
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullMapperHelper::GetNeedToRebuildShaders(
  vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act)
{
  bool rebuild = this->Superclass::GetNeedToRebuildShaders(cellBO, ren, act);
  if (this->IsHullPrimitive(&cellBO))
  {
    auto it = this->BuiltOverlap.find(&cellBO);
    const int state = this->UploadOverlap ? 1 : 0;
    if (it == this->BuiltOverlap.end() || it->second != state)
    {
      rebuild = true;
    }
    if (rebuild)
    {
      this->BuiltOverlap[&cellBO] = state;
    }
  }
  return rebuild;
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapperHelper::SetMapperShaderParameters(
  vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act)
{
  this->Superclass::SetMapperShaderParameters(cellBO, ren, act);
  vtkShaderProgram* prog = cellBO.Program;
  if (!prog || !this->IsHullPrimitive(&cellBO) || !prog->IsUniformUsed("beMode"))
  {
    return;
  }
  vtkBEFiberHullMapper* p = this->GetHullParent();
  auto f3 = [](const double* d, float* f) {
    f[0] = static_cast<float>(d[0]);
    f[1] = static_cast<float>(d[1]);
    f[2] = static_cast<float>(d[2]);
  };
  auto setf = [prog](const char* name, double v) {
    if (prog->IsUniformUsed(name))
    {
      prog->SetUniformf(name, static_cast<float>(v));
    }
  };
  auto set3 = [prog, &f3](const char* name, const double* v) {
    if (prog->IsUniformUsed(name))
    {
      float f[3];
      f3(v, f);
      prog->SetUniform3f(name, f);
    }
  };
  auto seti = [prog](const char* name, int v) {
    if (prog->IsUniformUsed(name))
    {
      prog->SetUniformi(name, v);
    }
  };

  seti("beMode", p->GetCutawayMode());
  seti("beInward", p->OuterWallBackFacing(act) ? 1 : 0);
  setf("beMarkerRadius", p->GetMarkerRadius());
  setf("beFacing", p->GetFacingThreshold());
  setf("beFacingSmooth", p->GetCutawaySmoothness());
  set3("bePlaneColor", p->GetPlaneOutlineColor());
  setf("bePlaneWidth", p->GetPlaneOutlineWidth());
  setf("beCutOpacity", p->GetCutawayOpacity());
  setf("beAlphaCut", p->GetAlphaCut());
  seti("beDither", p->GetDitheredTransparency() ? 1 : 0);
  // hardware selection draws everything, whatever route the frame takes
  seti("beLayer", ren->GetSelector() ? 0 : p->GetRenderLayer());
  seti("beMarkOverlap", p->GetIntersectionMarking() ? 1 : 0);
  set3("beOverlapColor", p->GetIntersectionColor());
  setf("beOverlapOpacity", p->GetIntersectionOpacity());
  setf("beOverlapWidth", p->GetIntersectionWidth());

  // The outline bands may not grow past a small part of the hull (fwidth explodes where the
  // surface turns away): the plane's in view units, so of the hull as the actor places it
  // (Scale), the overlap's in the data's own units (the Overlap array's).
  double b[6];
  p->GetBounds(b);
  double diag = 0.0;
  double placedDiag = 0.0;
  if (b[1] >= b[0])
  {
    diag = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
      (b[5] - b[4]) * (b[5] - b[4]));
    vtkMatrix4x4* m = act->GetMatrix();
    double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
    double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
    for (int c = 0; c < 8; ++c)
    {
      const double in[4] = { b[c & 1], b[2 + ((c >> 1) & 1)], b[4 + ((c >> 2) & 1)], 1.0 };
      double out[4];
      m->MultiplyPoint(in, out);
      for (int k = 0; k < 3; ++k)
      {
        const double v = out[3] != 0.0 ? out[k] / out[3] : out[k];
        lo[k] = std::min(lo[k], v);
        hi[k] = std::max(hi[k], v);
      }
    }
    placedDiag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
      (hi[2] - lo[2]) * (hi[2] - lo[2]));
  }
  setf("bePlaneMaxWorld", placedDiag > 0.0 ? 0.02 * placedDiag : 1.0);
  setf("beOverlapMax", diag > 0.0 ? 0.02 * diag : 1.0);

  // Pixels of the whole image (tile-aware), relative to whatever viewport is current (the
  // window's, or the silhouette pass's own texture).
  double center[2];
  double radius;
  double offset[2];
  p->ViewCenterCircle(ren, center, radius, offset);
  if (prog->IsUniformUsed("beFragOffset"))
  {
    float f[2] = { static_cast<float>(offset[0]), static_cast<float>(offset[1]) };
    prog->SetUniform2f("beFragOffset", f);
  }
  if (prog->IsUniformUsed("beViewCenter"))
  {
    float f[2] = { static_cast<float>(center[0]), static_cast<float>(center[1]) };
    prog->SetUniform2f("beViewCenter", f);
  }
  setf("beViewRadius", radius);
  setf("beViewSmooth", p->GetCutawaySmoothness() * radius);

  // the far wall's depth (folds cut too): a texture of the renderer's tiled size, whose
  // texel for this fragment is gl_FragCoord minus the current viewport's origin
  // (not in use, the sampler still gets a unit of its own, with a 1x1 texture: left at unit
  // 0 it could name a texture this very draw renders into, or clash with a sampler of
  // another type there)
  // (drawn for selection renders too: vtkBEFiberHullSilhouetteMapper::PrepareSelection)
  vtkTextureObject* far = p->CutsFolds() ? p->GetFarDepth() : nullptr;
  if (prog->IsUniformUsed("beFarDepth"))
  {
    vtkTextureObject* bound = far;
    if (!bound)
    {
      auto* win = static_cast<vtkOpenGLRenderWindow*>(ren->GetRenderWindow());
      if (this->FarUnused->GetContext() != win || !this->FarUnused->GetHandle())
      {
        this->FarUnused->SetContext(win);
        this->FarUnused->AllocateDepth(1, 1, vtkTextureObject::Float32);
      }
      bound = this->FarUnused;
    }
    bound->Activate();
    this->FarActive = bound;
    prog->SetUniformi("beFarDepth", bound->GetTextureUnit());
    int glvp[4];
    static_cast<vtkOpenGLRenderer*>(ren)->GetState()->vtkglGetIntegerv(GL_VIEWPORT, glvp);
    float f[2] = { static_cast<float>(-glvp[0]), static_cast<float>(-glvp[1]) };
    prog->SetUniform2f("beFarOffset", f);
  }
  seti("beFarOn", far && this->FarActive == far ? 1 : 0);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapperHelper::ReleaseGraphicsResources(vtkWindow* win)
{
  this->FarUnused->ReleaseGraphicsResources(win);
  this->Superclass::ReleaseGraphicsResources(win);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapperHelper::RenderPieceFinish(vtkRenderer* ren, vtkActor* act)
{
  if (this->FarActive)
  {
    this->FarActive->Deactivate();
    this->FarActive = nullptr;
  }
  this->Superclass::RenderPieceFinish(ren, act);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapperHelper::SetCameraShaderParameters(
  vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act)
{
  this->Superclass::SetCameraShaderParameters(cellBO, ren, act);
  vtkShaderProgram* prog = cellBO.Program;
  if (!prog || !this->IsHullPrimitive(&cellBO) || !prog->IsUniformUsed("beMCVC"))
  {
    return;
  }
  vtkCamera* cam = ren->GetActiveCamera();
  vtkNew<vtkMatrix4x4> mcvc;
  vtkNew<vtkMatrix4x4> vbovc;
  vtkBEViewMatrices(ren, act, this->VBOs->GetVBO("vertexMC"), this->VBOShiftScale, mcvc, vbovc);
  prog->SetUniformMatrix("beMCVC", vbovc);

  // Marker and plane are given in world coordinates; the shader compares in view coordinates.
  vtkBEFiberHullMapper* p = this->GetHullParent();
  if (prog->IsUniformUsed("beMarkerVC"))
  {
    double m[3];
    WorldToView(cam, p->GetMarkerPosition(), m);
    float f[3] = { static_cast<float>(m[0]), static_cast<float>(m[1]), static_cast<float>(m[2]) };
    prog->SetUniform3f("beMarkerVC", f);
  }
  if (prog->IsUniformUsed("bePlaneVC"))
  {
    const double* o = p->GetPlaneOrigin();
    const double* n = p->GetPlaneNormal();
    double ovc[3];
    double tip[3] = { o[0] + n[0], o[1] + n[1], o[2] + n[2] };
    double tvc[3];
    WorldToView(cam, o, ovc);
    WorldToView(cam, tip, tvc);
    double nvc[3] = { tvc[0] - ovc[0], tvc[1] - ovc[1], tvc[2] - ovc[2] };
    const double len = std::sqrt(nvc[0] * nvc[0] + nvc[1] * nvc[1] + nvc[2] * nvc[2]);
    for (double& c : nvc)
    {
      c /= (len > 0.0 ? len : 1.0);
    }
    float plane[4] = { static_cast<float>(nvc[0]), static_cast<float>(nvc[1]),
      static_cast<float>(nvc[2]),
      static_cast<float>(-(nvc[0] * ovc[0] + nvc[1] * ovc[1] + nvc[2] * ovc[2])) };
    prog->SetUniform4f("bePlaneVC", plane);
  }
  if (prog->IsUniformUsed("beParallel"))
  {
    prog->SetUniformi("beParallel", cam->GetParallelProjection() ? 1 : 0);
  }
}

//------------------------------------------------------------------------------
bool vtkBEFiberHullMapperHelper::GetNeedToRebuildBufferObjects(vtkRenderer* ren, vtkActor* act)
{
  bool rebuild = this->Superclass::GetNeedToRebuildBufferObjects(ren, act);
  vtkBEFiberHullMapper* parent = this->GetHullParent();
  return rebuild || (parent && this->VBOBuildTime < parent->GetOverlapTime());
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapperHelper::BuildBufferObjects(vtkRenderer* ren, vtkActor* act)
{
  // Upload the overlap attribute when marking is on and some block has the array; every block
  // then gets one (all blocks share one VBO per attribute, aligned with vertexMC).
  vtkBEFiberHullMapper* parent = this->GetHullParent();
  if (parent)
  {
    parent->CountBufferBuild();
  }
  this->UploadOverlap = false;
  if (parent && parent->GetIntersectionMarking() && parent->GetOverlapArrayName()[0])
  {
    for (auto& it : this->Data)
    {
      if (it.second->Data->GetPointData()->GetArray(parent->GetOverlapArrayName()))
      {
        this->UploadOverlap = true;
        break;
      }
    }
  }
  this->Superclass::BuildBufferObjects(ren, act);
  this->Pending.clear();
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapperHelper::AppendOneBufferObject(vtkRenderer* ren, vtkActor* act,
  vtkCompositeMapperHelperData* hdata, vtkIdType& voffset, std::vector<unsigned char>& colors,
  std::vector<float>& norms)
{
  vtkPolyData* poly = hdata->Data;
  vtkDataArray* pts = poly->GetPoints() ? poly->GetPoints()->GetData() : nullptr;

  // The superclass appends this block's points or reuses an earlier block's; append the
  // overlap exactly when it appended.
  vtkIdType offset = 0;
  vtkIdType before = 0;
  vtkIdType after = 0;
  if (pts)
  {
    this->VBOs->ArrayExists("vertexMC", pts, offset, before);
  }
  this->Superclass::AppendOneBufferObject(ren, act, hdata, voffset, colors, norms);
  if (!this->UploadOverlap || !pts || pts->GetNumberOfTuples() == 0)
  {
    return;
  }
  this->VBOs->ArrayExists("vertexMC", pts, offset, after);
  if (after <= before)
  {
    return;
  }
  const vtkIdType n = poly->GetNumberOfPoints();
  auto values = vtkSmartPointer<vtkFloatArray>::New();
  values->SetNumberOfTuples(n);
  vtkDataArray* arr = poly->GetPointData()->GetArray(this->GetHullParent()->GetOverlapArrayName());
  if (arr && arr->GetNumberOfTuples() < n)
  {
    arr = nullptr;
  }
  for (vtkIdType i = 0; i < n; ++i)
  {
    values->SetValue(i, arr ? static_cast<float>(arr->GetComponent(i, 0)) : NoOverlap);
  }
  this->Pending.push_back(values);
  this->VBOs->AppendDataArray("beOverlapMC", values, VTK_FLOAT);
}

//------------------------------------------------------------------------------
void vtkBEFiberHullMapperHelper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "UploadOverlap: " << this->UploadOverlap << "\n";
}
