/**
 * @class vtkBEFiberHullMapperHelper
 * @brief The vtkCompositeMapperHelper2 behind vtkBEFiberHullMapper (private to the module).
 *
 * For the hull's triangles and strips it splices the cutaway and marking code of
 * Shaders/vtkBEFiberHull{VS,FS}.glsl around VTK's own shader code, uploads the overlap point
 * array as one more vertex attribute when intersection marking is on, and sets the uniforms
 * from the parent mapper on every draw (so parameter changes never rebuild buffers or
 * shaders).
 */
#ifndef vtkBEFiberHullMapperHelper_h
#define vtkBEFiberHullMapperHelper_h

// vtkCompositeMapperHelper2.h uses these without including them.
#include "vtkNew.h"           // for vtkNew
#include "vtkTextureObject.h" // for vtkNew<vtkTextureObject>
#include "vtkHardwareSelector.h"
#include "vtkOpenGLCellToVTKCellMap.h"
// clang-format off
#include "vtkCompositeMapperHelper2.h"
// clang-format on

#include <map>    // for std::map
#include <vector> // for std::vector

#include "vtkSmartPointer.h" // for vtkSmartPointer

class vtkBEFiberHullMapper;
class vtkTextureObject;

class vtkBEFiberHullMapperHelper : public vtkCompositeMapperHelper2
{
public:
  static vtkBEFiberHullMapperHelper* New();
  vtkTypeMacro(vtkBEFiberHullMapperHelper, vtkCompositeMapperHelper2);
  void PrintSelf(ostream& os, vtkIndent indent) override;

protected:
  vtkBEFiberHullMapperHelper();
  ~vtkBEFiberHullMapperHelper() override;

  /// True for the primitives that get the hull code (triangles and strips).
  bool IsHullPrimitive(vtkOpenGLHelper* cellBO);

  void ReplaceShaderValues(
    std::map<vtkShader::Type, vtkShader*> shaders, vtkRenderer* ren, vtkActor* act) override;
  bool GetNeedToRebuildShaders(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) override;
  void SetMapperShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) override;
  void SetCameraShaderParameters(vtkOpenGLHelper& cellBO, vtkRenderer* ren, vtkActor* act) override;

  bool GetNeedToRebuildBufferObjects(vtkRenderer* ren, vtkActor* act) override;
  void BuildBufferObjects(vtkRenderer* ren, vtkActor* act) override;
  void AppendOneBufferObject(vtkRenderer* ren, vtkActor* act, vtkCompositeMapperHelperData* hdata,
    vtkIdType& voffset, std::vector<unsigned char>& colors, std::vector<float>& norms) override;

  vtkBEFiberHullMapper* GetHullParent();

  /// Releases the far-wall depth texture's unit after the draw.
  void RenderPieceFinish(vtkRenderer* ren, vtkActor* act) override;

public:
  void ReleaseGraphicsResources(vtkWindow* win) override;

protected:
  // the far-wall depth texture activated for this draw, if any
  vtkTextureObject* FarActive = nullptr;
  // bound to the far-depth sampler when no far depth is used
  vtkNew<vtkTextureObject> FarUnused;

  // Set in BuildBufferObjects: is the overlap attribute uploaded?
  bool UploadOverlap = false;
  // the UploadOverlap each program was built for
  std::map<vtkOpenGLHelper*, int> BuiltOverlap;
  // attributes appended while the buffers are built (the VBO group stores raw pointers)
  std::vector<vtkSmartPointer<vtkDataArray>> Pending;

private:
  vtkBEFiberHullMapperHelper(const vtkBEFiberHullMapperHelper&) = delete;
  void operator=(const vtkBEFiberHullMapperHelper&) = delete;
};

#endif
