/**
 * @class vtkBEStreamtubesMapperHelper
 * @brief The vtkCompositeMapperHelper2 behind vtkBEStreamtubesMapper (private to the module).
 *
 * vtkCompositePolyDataMapper2 draws through helpers; vtkBEStreamtubesMapper::CreateHelper()
 * returns this one. For the line primitives only, it
 *  - appends two vertex attributes after the superclass has appended a block's points:
 *    beTangentMC (unit tangent, w = polyline start/end flags, from the geometry) and
 *    beValueMC (ISMI and distance arrays as floats, when any block has them);
 *  - swaps in the streamtubes geometry shader and splices its vertex and fragment code around
 *    VTK's own (color, lighting, picking, clipping and depth peeling code stay VTK's);
 *  - lights lines as surfaces (VTK lights lines only when they carry normals);
 *  - sets its uniforms from the parent mapper on every draw, so parameter changes never rebuild
 *    buffers or shaders.
 */
#ifndef vtkBEStreamtubesMapperHelper_h
#define vtkBEStreamtubesMapperHelper_h

// vtkCompositeMapperHelper2.h uses these without including them.
#include "vtkHardwareSelector.h"
#include "vtkOpenGLCellToVTKCellMap.h"
// clang-format off
#include "vtkCompositeMapperHelper2.h"
// clang-format on

class vtkBEStreamtubesMapper;

class vtkBEStreamtubesMapperHelper : public vtkCompositeMapperHelper2
{
public:
  static vtkBEStreamtubesMapperHelper* New();
  vtkTypeMacro(vtkBEStreamtubesMapperHelper, vtkCompositeMapperHelper2);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Bytes of this helper's vertex and index buffers on the GPU.
  size_t GetGPUBufferBytes();

protected:
  vtkBEStreamtubesMapperHelper();
  ~vtkBEStreamtubesMapperHelper() override;

  /// True when cellBO's lines are drawn as streamtubes in the current pass.
  bool DrawsTubes(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act);

  /// The color coding cellBO's shader is built for.
  int ActiveColorCoding(vtkOpenGLHelper& cellBO);

  /// True when cellBO's lines are drawn as points for point picking.
  bool PointPickingLines(vtkOpenGLHelper& cellBO, vtkRenderer* ren);

  void GetShaderTemplate(
    std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* act) override;
  void ReplaceShaderValues(
    std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* act) override;
  bool GetNeedToRebuildShaders(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) override;
  void SetMapperShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) override;
  void SetCameraShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) override;

  bool GetNeedToRebuildBufferObjects(vtkRenderer* ren, vtkActor* act) override;
  void BuildBufferObjects(vtkRenderer* ren, vtkActor* act) override;
  void AppendOneBufferObject(vtkRenderer* ren, vtkActor* act, vtkCompositeMapperHelperData* hdata,
    vtkIdType& voffset, std::vector<unsigned char>& colors, std::vector<float>& norms) override;

  vtkBEStreamtubesMapper* GetStreamtubesParent();

  /// The parent's DepthMode resolved for this render: true for exact (per-fragment) depth.
  /// DEPTH_AUTOMATIC compares the tubes' radius on screen at the centre of the actor's
  /// bounds with AutomaticFoldPixels, with a 10% hysteresis so a view near the threshold does
  /// not recompile the shader on every frame.
  bool UseExactDepth(vtkRenderer* ren, vtkActor* act);
  bool ExactDepthNow = false;

  // Set in BuildBufferObjects: does any block carry the ISMI / distance array?
  bool UploadValues = false;
  int ValuesPresent = 0; // bit 0 ISMI, bit 1 distance

private:
  vtkBEStreamtubesMapperHelper(const vtkBEStreamtubesMapperHelper&) = delete;
  void operator=(const vtkBEStreamtubesMapperHelper&) = delete;
};

#endif
