#include "vtkBEStreamtubesMapperHelper.h"

#include "vtkBEStreamtubesMapper.h"
#include "vtkBEViewMatrices.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkLookupTable.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLActor.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLHelper.h"
#include "vtkOpenGLIndexBufferObject.h"
#include "vtkOpenGLRenderer.h"
#include "vtkOpenGLVertexBufferObject.h"
#include "vtkOpenGLVertexBufferObjectGroup.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkProperty.h"
#include "vtkShader.h"
#include "vtkShaderProgram.h"
#include "vtkShaderProperty.h"
#include "vtkSmartPointer.h"

// GLSL sources, embedded at build time by vtk_encode_string (Shaders/*.glsl).
#include "vtkBEStreamtubesFS.h"
#include "vtkBEStreamtubesGS.h"
#include "vtkBEStreamtubesVS.h"

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>

namespace
{
// Missing ISMI/distance values; the fragment shader draws the NaN color below -1e19.
constexpr float MissingValue = -1e20f;

// Flags in the tangent's w component.
constexpr float FirstPointFlag = 1.0f;
constexpr float LastPointFlag = 2.0f;

/// The text of a "//BE::name" section of a shader file: from the line after the marker to the
/// next marker or the end.
std::string Section(const char* source, const char* name)
{
  const std::string src(source);
  const std::string marker = std::string("//BE::") + name;
  std::size_t pos = src.find(marker + "\n");
  if (pos == std::string::npos)
  {
    return std::string();
  }
  pos += marker.size() + 1;
  const std::size_t end = src.find("//BE::", pos);
  return src.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
}

void Normalize(double v[3])
{
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n > 0.0)
  {
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
  }
}

/// Per-point unit tangents of the polylines (bisector of the incoming and outgoing segment
/// directions, so the strip's side vector is symmetric at each joint) and start/end flags.
/// Points not on any line get a zero tangent.
vtkSmartPointer<vtkFloatArray> ComputeTangents(vtkPolyData* poly)
{
  vtkIdType npts = poly->GetNumberOfPoints();
  auto tangents = vtkSmartPointer<vtkFloatArray>::New();
  tangents->SetNumberOfComponents(4);
  tangents->SetNumberOfTuples(npts);
  float* t = tangents->GetPointer(0);
  std::fill(t, t + 4 * npts, 0.0f);

  vtkPoints* points = poly->GetPoints();
  vtkCellArray* lines = poly->GetLines();
  if (!lines || lines->GetNumberOfCells() == 0)
  {
    return tangents;
  }
  auto iter = vtk::TakeSmartPointer(lines->NewIterator());
  vtkIdType n;
  const vtkIdType* ids;
  double a[3], b[3], c[3], din[3], dout[3], tan[3];
  for (iter->GoToFirstCell(); !iter->IsDoneWithTraversal(); iter->GoToNextCell())
  {
    iter->GetCurrentCell(n, ids);
    if (n < 2)
    {
      continue;
    }
    for (vtkIdType j = 0; j < n; ++j)
    {
      points->GetPoint(ids[j], b);
      din[0] = din[1] = din[2] = dout[0] = dout[1] = dout[2] = 0.0;
      if (j > 0)
      {
        points->GetPoint(ids[j - 1], a);
        din[0] = b[0] - a[0];
        din[1] = b[1] - a[1];
        din[2] = b[2] - a[2];
        Normalize(din);
      }
      if (j + 1 < n)
      {
        points->GetPoint(ids[j + 1], c);
        dout[0] = c[0] - b[0];
        dout[1] = c[1] - b[1];
        dout[2] = c[2] - b[2];
        Normalize(dout);
      }
      tan[0] = din[0] + dout[0];
      tan[1] = din[1] + dout[1];
      tan[2] = din[2] + dout[2];
      if (tan[0] * tan[0] + tan[1] * tan[1] + tan[2] * tan[2] < 1e-12)
      {
        // a fold back onto itself (or a repeated point): keep the incoming direction
        tan[0] = j > 0 ? din[0] : dout[0];
        tan[1] = j > 0 ? din[1] : dout[1];
        tan[2] = j > 0 ? din[2] : dout[2];
      }
      Normalize(tan);
      float* tj = t + 4 * ids[j];
      tj[0] = static_cast<float>(tan[0]);
      tj[1] = static_cast<float>(tan[1]);
      tj[2] = static_cast<float>(tan[2]);
      tj[3] = (j == 0 ? FirstPointFlag : 0.0f) + (j + 1 == n ? LastPointFlag : 0.0f);
    }
  }
  return tangents;
}

/// (ISMI, distance) per point as floats; MissingValue where the block lacks an array.
vtkSmartPointer<vtkFloatArray> ComputeValues(
  vtkPolyData* poly, const char* ismiName, const char* distName)
{
  vtkIdType npts = poly->GetNumberOfPoints();
  auto values = vtkSmartPointer<vtkFloatArray>::New();
  values->SetNumberOfComponents(2);
  values->SetNumberOfTuples(npts);
  vtkDataArray* arrays[2] = { poly->GetPointData()->GetArray(ismiName),
    poly->GetPointData()->GetArray(distName) };
  for (int c = 0; c < 2; ++c)
  {
    vtkDataArray* arr = arrays[c];
    if (arr && arr->GetNumberOfTuples() < npts)
    {
      arr = nullptr;
    }
    for (vtkIdType i = 0; i < npts; ++i)
    {
      values->SetTypedComponent(
        i, c, arr ? static_cast<float>(arr->GetComponent(i, 0)) : MissingValue);
    }
  }
  return values;
}

bool HasValueArray(vtkPolyData* poly, const char* name)
{
  return name && name[0] && poly->GetPointData()->GetArray(name) != nullptr;
}
}

//------------------------------------------------------------------------------
vtkStandardNewMacro(vtkBEStreamtubesMapperHelper);

//------------------------------------------------------------------------------
vtkBEStreamtubesMapperHelper::vtkBEStreamtubesMapperHelper() = default;

//------------------------------------------------------------------------------
vtkBEStreamtubesMapperHelper::~vtkBEStreamtubesMapperHelper() = default;

//------------------------------------------------------------------------------
vtkBEStreamtubesMapper* vtkBEStreamtubesMapperHelper::GetStreamtubesParent()
{
  return static_cast<vtkBEStreamtubesMapper*>(this->Parent);
}

//------------------------------------------------------------------------------
bool vtkBEStreamtubesMapperHelper::DrawsTubes(
  vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act)
{
  if (!this->Parent)
  {
    return false;
  }
  vtkProperty* prop = act->GetProperty();
  if (&cellBO == &this->Primitives[PrimitiveLines])
  {
    if (this->GetOpenGLMode(prop->GetRepresentation(), PrimitiveLines) != GL_LINES)
    {
      return false;
    }
  }
  else if (&cellBO == &this->SelectionPrimitives[PrimitiveLines])
  {
    // the mapper's own selection highlight (interactive selection in ParaView)
    if (this->GetOpenGLMode(this->SelectionType, PrimitiveLines) != GL_LINES)
    {
      return false;
    }
  }
  else
  {
    return false;
  }
  // VTK's tube imitation has its own geometry shader; point picking draws points.
  if (prop->GetRenderLinesAsTubes())
  {
    return false;
  }
  vtkHardwareSelector* selector = ren->GetSelector();
  if (selector && this->PopulateSelectionSettings &&
    selector->GetFieldAssociation() == vtkDataObject::FIELD_ASSOCIATION_POINTS)
  {
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkBEStreamtubesMapperHelper::PointPickingLines(vtkOpenGLHelper& cellBO, vtkRenderer* ren)
{
  vtkHardwareSelector* selector = ren->GetSelector();
  return this->Parent && &cellBO == &this->Primitives[PrimitiveLines] && selector &&
    this->PopulateSelectionSettings &&
    selector->GetFieldAssociation() == vtkDataObject::FIELD_ASSOCIATION_POINTS;
}

//------------------------------------------------------------------------------
int vtkBEStreamtubesMapperHelper::ActiveColorCoding(vtkOpenGLHelper& cellBO)
{
  // the selection highlight keeps the selection color
  if (!this->Parent || &cellBO == &this->SelectionPrimitives[PrimitiveLines])
  {
    return vtkBEStreamtubesMapper::COLOR_MAP;
  }
  return this->GetStreamtubesParent()->GetColorCoding();
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapperHelper::GetShaderTemplate(
  std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* act)
{
  this->Superclass::GetShaderTemplate(shaders, ren, act);
  if (this->DrawsTubes(*this->LastBoundBO, ren, act))
  {
    shaders[vtkShader::Geometry]->SetSource(vtkBEStreamtubesGS);
  }
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapperHelper::ReplaceShaderValues(
  std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* act)
{
  if (!this->DrawsTubes(*this->LastBoundBO, ren, act))
  {
    this->Superclass::ReplaceShaderValues(shaders, ren, act);
    if (this->PointPickingLines(*this->LastBoundBO, ren))
    {
      std::string VS = shaders[vtkShader::Vertex]->GetSource();
      vtkShaderProgram::Substitute(VS, "//VTK::Normal::Dec",
        "//VTK::Normal::Dec\n" + Section(vtkBEStreamtubesVS, "PickDec"));
      // after VTK's gl_Position, at the end of main()
      vtkShaderProgram::Substitute(VS, "//VTK::CustomEnd::Impl",
        Section(vtkBEStreamtubesVS, "PickImpl") + "//VTK::CustomEnd::Impl");
      shaders[vtkShader::Vertex]->SetSource(VS);
    }
    return;
  }

  std::string VS = shaders[vtkShader::Vertex]->GetSource();
  std::string GS = shaders[vtkShader::Geometry]->GetSource();
  std::string FS = shaders[vtkShader::Fragment]->GetSource();

  // Compile-time variants, because llvmpipe runs both sides of every branch: the
  // ISMI/distance attribute and its varyings exist only when uploaded, and only the active
  // color coding's code is there (switching codings recompiles this shader, nothing else).
  std::string defines = "//VTK::System::Dec\n#define BE_COLOR_CODING " +
    std::to_string(this->ActiveColorCoding(*this->LastBoundBO)) + "\n";
  if (this->UploadValues)
  {
    defines += "#define BE_VALUES\n";
  }
  if (this->ExactDepthNow)
  {
    defines += "#define BE_EXACT_DEPTH\n";
  }
  for (std::string* src : { &VS, &GS, &FS })
  {
    vtkShaderProgram::Substitute(*src, "//VTK::System::Dec", defines);
  }

  // Keep VTK's tags where VTK's code must still go in after ours.
  vtkShaderProgram::Substitute(
    VS, "//VTK::Normal::Dec", "//VTK::Normal::Dec\n" + Section(vtkBEStreamtubesVS, "Dec"));
  vtkShaderProgram::Substitute(
    VS, "//VTK::Normal::Impl", "//VTK::Normal::Impl\n" + Section(vtkBEStreamtubesVS, "Impl"));

  vtkShaderProgram::Substitute(
    FS, "//VTK::Normal::Dec", "//VTK::Normal::Dec\n" + Section(vtkBEStreamtubesFS, "Dec"));
  // vertexVC becomes the tube's surface point (VTK's lighting uses it for the view vector).
  vtkShaderProgram::Substitute(
    FS, "//VTK::PositionVC::Impl", Section(vtkBEStreamtubesFS, "PositionVC"));
  vtkShaderProgram::Substitute(FS, "//VTK::UniformFlow::Impl",
    Section(vtkBEStreamtubesFS, "UniformFlow") + "//VTK::UniformFlow::Impl");
  // Our depth replaces VTK's (and its coincident-topology offset, meant for flat lines);
  // without the tag, depth peeling keeps the depth we write.
  vtkShaderProgram::Substitute(FS, "//VTK::Depth::Impl", Section(vtkBEStreamtubesFS, "Depth"));
  vtkShaderProgram::Substitute(
    FS, "//VTK::Color::Impl", "//VTK::Color::Impl\n" + Section(vtkBEStreamtubesFS, "Color"));
  vtkShaderProgram::Substitute(FS, "//VTK::Normal::Impl", Section(vtkBEStreamtubesFS, "Normal"));
  vtkShaderProgram::Substitute(
    FS, "//VTK::Light::Impl", "//VTK::Light::Impl\n" + Section(vtkBEStreamtubesFS, "Light"));

  shaders[vtkShader::Vertex]->SetSource(VS);
  shaders[vtkShader::Geometry]->SetSource(GS);
  shaders[vtkShader::Fragment]->SetSource(FS);

  this->Superclass::ReplaceShaderValues(shaders, ren, act);

  // VTK's Phong loop computes a pow() per light even when the specular intensity is 0
  // (ParaView's default), a good part of this shader's cost on llvmpipe: drop those terms
  // then (they are multiplied by 0, so the image is the same). Any property change rebuilds
  // the shaders anyway (vtkOpenGLPolyDataMapper checks the property's mtime).
  if (act->GetProperty()->GetSpecular() == 0.0)
  {
    FS = shaders[vtkShader::Fragment]->GetSource();
    static const std::regex specularTerm(
      "\\n[ ]*sf = sign\\(df\\)\\*pow\\([^;]*\\);\\n[ ]*specular \\+= \\(sf \\* lightColor[0-9]+\\);");
    FS = std::regex_replace(FS, specularTerm, "");
    shaders[vtkShader::Fragment]->SetSource(FS);
  }

  // VTK passes its per-vertex outputs through as "x[i]", i the input vertex of the emitted
  // one; the tube's quad reaches past the segment's end points, so interpolate along the
  // segment instead (beT, see the geometry shader). Integer outputs (ids) stay as they are.
  GS = shaders[vtkShader::Geometry]->GetSource();
  static const std::regex passThrough("([A-Za-z_][A-Za-z0-9_]*)\\[i\\]");
  std::string rewritten;
  auto begin = std::sregex_iterator(GS.begin(), GS.end(), passThrough);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it)
  {
    const std::smatch& m = *it;
    const std::string name = m[1].str();
    rewritten += GS.substr(last, m.position(0) - last);
    if (name.find("vertexID") != std::string::npos)
    {
      rewritten += m.str(0);
    }
    else
    {
      rewritten += "mix(" + name + "[0], " + name + "[1], beT)";
    }
    last = m.position(0) + m.length(0);
  }
  rewritten += GS.substr(last);
  shaders[vtkShader::Geometry]->SetSource(rewritten);
  if (getenv("BE_STREAMTUBES_DUMP_SHADERS"))
  {
    cerr << "=== VS\n" << shaders[vtkShader::Vertex]->GetSource() << "\n=== GS\n" << rewritten
         << "\n=== FS\n" << shaders[vtkShader::Fragment]->GetSource() << endl;
  }
}

//------------------------------------------------------------------------------
bool vtkBEStreamtubesMapperHelper::UseExactDepth(vtkRenderer* ren, vtkActor* act)
{
  vtkBEStreamtubesMapper* parent = this->GetStreamtubesParent();
  const int mode = parent->GetDepthMode();
  if (mode != vtkBEStreamtubesMapper::DEPTH_AUTOMATIC)
  {
    return mode == vtkBEStreamtubesMapper::DEPTH_EXACT;
  }
  double b[6];
  act->GetBounds(b);
  vtkCamera* cam = ren->GetActiveCamera();
  int size[2];
  int origin[2];
  ren->GetTiledSizeAndOrigin(&size[0], &size[1], &origin[0], &origin[1]);
  if (!cam || !(b[0] <= b[1]) || size[1] < 1)
  {
    return true; // nothing to judge by: the exact route
  }
  // world radius: the model radius times the actor's largest scale
  vtkNew<vtkMatrix4x4> m;
  act->GetMatrix(m);
  double scale = 0.0;
  for (int j = 0; j < 3; ++j)
  {
    const double c = std::sqrt(m->GetElement(0, j) * m->GetElement(0, j) +
      m->GetElement(1, j) * m->GetElement(1, j) + m->GetElement(2, j) * m->GetElement(2, j));
    scale = std::max(scale, c);
  }
  const double radius = parent->GetTubeRadius() * scale;
  double pixels = 0.0;
  if (cam->GetParallelProjection())
  {
    pixels = radius * size[1] / (2.0 * std::max(cam->GetParallelScale(), 1e-30));
  }
  else
  {
    const double* eye = cam->GetPosition();
    const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
    const double d = std::sqrt((c[0] - eye[0]) * (c[0] - eye[0]) + (c[1] - eye[1]) * (c[1] - eye[1]) +
      (c[2] - eye[2]) * (c[2] - eye[2]));
    if (d <= radius)
    {
      return true;
    }
    const double t = std::tan(0.5 * vtkMath::RadiansFromDegrees(cam->GetViewAngle()));
    pixels = radius * size[1] / (2.0 * d * std::max(t, 1e-12));
  }
  const double limit = vtkBEStreamtubesMapper::AutomaticFoldPixels * (this->ExactDepthNow ? 0.9 : 1.1);
  return pixels > limit;
}

//------------------------------------------------------------------------------
bool vtkBEStreamtubesMapperHelper::GetNeedToRebuildShaders(
  vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act)
{
  if (!this->DrawsTubes(cellBO, ren, act))
  {
    return this->Superclass::GetNeedToRebuildShaders(cellBO, ren, act);
  }

  // The superclass lights lines only when they carry normals; a tube is always lit (when the
  // property has lighting on), with the renderer's lights.
  int lightComplexity = 0;
  int lightCount = 0;
  if (act->GetProperty()->GetLighting())
  {
    vtkOpenGLRenderer* oren = static_cast<vtkOpenGLRenderer*>(ren);
    lightComplexity = oren->GetLightingComplexity();
    lightCount = oren->GetLightingCount();
  }
  auto& info = this->PrimitiveInfo[&cellBO];
  if (info.LastLightComplexity != lightComplexity || info.LastLightCount != lightCount)
  {
    info.LightComplexityChanged.Modified();
    info.LastLightComplexity = lightComplexity;
    info.LastLightCount = lightCount;
  }

  // What the generated code depends on besides the mtimes below. Bit 0x8000 marks the
  // streamtubes variant, so switching to or from it always rebuilds.
  unsigned int key = 0x8000u;
  key |= this->CurrentInput->GetPointData()->GetNormals() ? 0x01u : 0u;
  key |= this->HaveCellScalars ? 0x02u : 0u;
  key |= this->HaveCellNormals ? 0x04u : 0u;
  key |= this->VBOs->GetNumberOfComponents("scalarColor") ? 0x20u : 0u;
  key |= static_cast<unsigned int>(this->VBOs->GetNumberOfComponents("tcoord") % 4) << 9;
  key |= act->GetBackfaceProperty() ? 0x2000u : 0u;
  key |= this->UploadValues ? 0x4000u : 0u;
  key |= static_cast<unsigned int>(this->ActiveColorCoding(cellBO)) << 16;
  this->ExactDepthNow = this->UseExactDepth(ren, act);
  key |= this->ExactDepthNow ? (1u << 24) : 0u;

  vtkMTimeType passTime = this->GetRenderPassStageMTime(act, &cellBO);
  if (cellBO.Program == nullptr || cellBO.ShaderSourceTime < this->GetMTime() ||
    cellBO.ShaderSourceTime < act->GetProperty()->GetMTime() ||
    cellBO.ShaderSourceTime < act->GetShaderProperty()->GetShaderMTime() ||
    cellBO.ShaderSourceTime < info.LightComplexityChanged ||
    cellBO.ShaderSourceTime < this->SelectionStateChanged || cellBO.ShaderSourceTime < passTime ||
    cellBO.ShaderChangeValue != key)
  {
    cellBO.ShaderChangeValue = key;
    return true;
  }
  return false;
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapperHelper::SetMapperShaderParameters(
  vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act)
{
  this->Superclass::SetMapperShaderParameters(cellBO, ren, act);
  vtkShaderProgram* prog = cellBO.Program;
  if (!prog || !prog->IsUniformUsed("beRadius"))
  {
    return;
  }
  vtkBEStreamtubesMapper* parent = this->GetStreamtubesParent();
  double radius = parent->GetTubeRadius();
  if (&cellBO == &this->SelectionPrimitives[PrimitiveLines])
  {
    radius *= 1.15; // the highlight wraps the tube instead of hiding inside it
  }
  prog->SetUniformf("beRadius", static_cast<float>(radius));
  if (prog->IsUniformUsed("beOutline"))
  {
    prog->SetUniformf("beOutline", static_cast<float>(parent->GetOutlineWidth()));
  }
  if (prog->IsUniformUsed("beMaxDistance"))
  {
    prog->SetUniformf("beMaxDistance", static_cast<float>(parent->GetMaxDistance()));
  }
  if (prog->IsUniformUsed("beHasValues"))
  {
    prog->SetUniformi("beHasValues", this->UploadValues ? this->ValuesPresent : 0);
  }
  if (prog->IsUniformUsed("beNanColor"))
  {
    double nan[4] = { 0.5, 0.5, 0.5, 1.0 };
    if (auto lut = vtkLookupTable::SafeDownCast(parent->GetLookupTable()))
    {
      lut->GetNanColor(nan);
    }
    else if (auto ctf = vtkColorTransferFunction::SafeDownCast(parent->GetLookupTable()))
    {
      ctf->GetNanColor(nan);
    }
    float c[3] = { static_cast<float>(nan[0]), static_cast<float>(nan[1]),
      static_cast<float>(nan[2]) };
    prog->SetUniform3f("beNanColor", c);
  }
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapperHelper::SetCameraShaderParameters(
  vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act)
{
  this->Superclass::SetCameraShaderParameters(cellBO, ren, act);
  vtkShaderProgram* prog = cellBO.Program;
  if (!prog || !(prog->IsUniformUsed("beVCDC") || prog->IsUniformUsed("beDepthZ")))
  {
    return;
  }

  // VTK 9.2 never sets VCDCMatrix for this mapper, and MCVCMatrix/normalMatrix are declared
  // only in some variants, so the tube shaders get their own matrices. They follow VTK's
  // (transposed) convention: products read left to right from model to display.
  vtkCamera* cam = ren->GetActiveCamera();
  vtkNew<vtkMatrix4x4> mcvc;  // model to view, without the VBO shift/scale
  vtkNew<vtkMatrix4x4> vbovc; // shifted/scaled VBO coordinates to view
  vtkMatrix4x4* vcdc =
    vtkBEViewMatrices(ren, act, this->VBOs->GetVBO("vertexMC"), this->VBOShiftScale, mcvc, vbovc);
  vtkNew<vtkMatrix3x3> tangentMatrix;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      tangentMatrix->SetElement(i, j, mcvc->GetElement(i, j));
    }
  }

  if (prog->IsUniformUsed("beVCDC"))
  {
    prog->SetUniformMatrix("beVCDC", vcdc);
  }
  if (prog->IsUniformUsed("beViewport"))
  {
    int size[2];
    int origin[2];
    ren->GetTiledSizeAndOrigin(&size[0], &size[1], &origin[0], &origin[1]);
    const float viewport[2] = { static_cast<float>(size[0]), static_cast<float>(size[1]) };
    prog->SetUniform2f("beViewport", viewport);
  }
  if (prog->IsUniformUsed("beDepthZ"))
  {
    // GLSL (M * v).z sums M[j][2] * v[j]; M[j] is row j of VTK's (transposed) key matrix
    float z[4];
    float w[4];
    for (int j = 0; j < 4; ++j)
    {
      z[j] = static_cast<float>(vcdc->GetElement(j, 2));
      w[j] = static_cast<float>(vcdc->GetElement(j, 3));
    }
    prog->SetUniform4f("beDepthZ", z);
    prog->SetUniform4f("beDepthW", w);
  }
  if (prog->IsUniformUsed("beTangentVCMC"))
  {
    vtkNew<vtkMatrix3x3> inverse;
    vtkMatrix3x3::Invert(tangentMatrix, inverse);
    prog->SetUniformMatrix("beTangentVCMC", inverse);
  }
  if (prog->IsUniformUsed("beMCVC"))
  {
    prog->SetUniformMatrix("beMCVC", vbovc);
  }
  if (prog->IsUniformUsed("beTangentMCVC"))
  {
    prog->SetUniformMatrix("beTangentMCVC", tangentMatrix);
  }
  if (prog->IsUniformUsed("beParallel"))
  {
    prog->SetUniformi("beParallel", cam->GetParallelProjection() ? 1 : 0);
  }
}

//------------------------------------------------------------------------------
bool vtkBEStreamtubesMapperHelper::GetNeedToRebuildBufferObjects(vtkRenderer* ren, vtkActor* act)
{
  bool rebuild = this->Superclass::GetNeedToRebuildBufferObjects(ren, act);
  vtkBEStreamtubesMapper* parent = this->GetStreamtubesParent();
  return rebuild || (parent && this->VBOBuildTime < parent->GetValueArraysTime());
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapperHelper::BuildBufferObjects(vtkRenderer* ren, vtkActor* act)
{
  // Upload the value attribute only when some block has one of the arrays; every block then
  // gets one (attributes of all blocks share one VBO and must stay aligned with vertexMC).
  vtkBEStreamtubesMapper* parent = this->GetStreamtubesParent();
  this->ValuesPresent = 0;
  for (auto& it : this->Data)
  {
    vtkPolyData* pd = it.second->Data;
    this->ValuesPresent |= HasValueArray(pd, parent->GetISMIArrayName()) ? 1 : 0;
    this->ValuesPresent |= HasValueArray(pd, parent->GetDistanceArrayName()) ? 2 : 0;
  }
  this->UploadValues = this->ValuesPresent != 0;
  this->Superclass::BuildBufferObjects(ren, act);
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapperHelper::AppendOneBufferObject(vtkRenderer* ren, vtkActor* act,
  vtkCompositeMapperHelperData* hdata, vtkIdType& voffset, std::vector<unsigned char>& colors,
  std::vector<float>& norms)
{
  vtkPolyData* poly = hdata->Data;
  vtkDataArray* pts = poly->GetPoints() ? poly->GetPoints()->GetData() : nullptr;

  // The superclass appends this block's points, or reuses those of an earlier block that
  // shares them; append our attributes exactly when it appended.
  vtkIdType offset = 0;
  vtkIdType before = 0;
  vtkIdType after = 0;
  if (pts)
  {
    this->VBOs->ArrayExists("vertexMC", pts, offset, before);
  }
  this->Superclass::AppendOneBufferObject(ren, act, hdata, voffset, colors, norms);
  if (!pts || pts->GetNumberOfTuples() == 0)
  {
    return;
  }
  this->VBOs->ArrayExists("vertexMC", pts, offset, after);
  if (after <= before)
  {
    return;
  }

  // AppendDataArray keeps a reference until the VBOs are built, then releases it: these
  // arrays do not stay in host memory.
  this->VBOs->AppendDataArray("beTangentMC", ComputeTangents(poly), VTK_FLOAT);
  if (this->UploadValues)
  {
    vtkBEStreamtubesMapper* parent = this->GetStreamtubesParent();
    this->VBOs->AppendDataArray("beValueMC",
      ComputeValues(poly, parent->GetISMIArrayName(), parent->GetDistanceArrayName()),
      VTK_FLOAT);
  }
}

//------------------------------------------------------------------------------
size_t vtkBEStreamtubesMapperHelper::GetGPUBufferBytes()
{
  size_t bytes = 0;
  for (const char* name :
    { "vertexMC", "normalMC", "scalarColor", "tcoord", "tangentMC", "beTangentMC", "beValueMC" })
  {
    if (vtkOpenGLVertexBufferObject* vbo = this->VBOs->GetVBO(name))
    {
      bytes += static_cast<size_t>(vbo->GetStride()) * vbo->GetNumberOfTuples();
    }
  }
  for (int i = PrimitiveStart; i < PrimitiveEnd; ++i)
  {
    bytes += this->Primitives[i].IBO->IndexCount * sizeof(unsigned int);
  }
  return bytes;
}

//------------------------------------------------------------------------------
void vtkBEStreamtubesMapperHelper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "UploadValues: " << this->UploadValues << "\n";
}
