// The matrices both representations' shaders need and VTK 9.2 does not always provide: model to
// view (with the actor's transform) and VBO coordinates to view (adding the VBO's shift/scale).
// They follow VTK's transposed convention (GLSL reads them column-major): products read left to
// right from model to view. Private to the Representations module; not wrapped.
#ifndef vtkBEViewMatrices_h
#define vtkBEViewMatrices_h

#include "vtkActor.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkOpenGLActor.h"
#include "vtkOpenGLCamera.h"
#include "vtkOpenGLVertexBufferObject.h"
#include "vtkRenderer.h"

/// Fills mcvc (model to view) and vbovc (shifted/scaled VBO coordinates to view); returns the
/// camera's view-to-display matrix (owned by the camera).
inline vtkMatrix4x4* vtkBEViewMatrices(vtkRenderer* ren, vtkActor* act,
  vtkOpenGLVertexBufferObject* vertexVBO, vtkMatrix4x4* vboShiftScale, vtkMatrix4x4* mcvc,
  vtkMatrix4x4* vbovc)
{
  vtkOpenGLCamera* cam = static_cast<vtkOpenGLCamera*>(ren->GetActiveCamera());
  vtkMatrix4x4* wcdc;
  vtkMatrix4x4* wcvc;
  vtkMatrix3x3* norms;
  vtkMatrix4x4* vcdc;
  cam->GetKeyMatrices(ren, wcvc, norms, vcdc, wcdc);
  if (act->GetIsIdentity())
  {
    mcvc->DeepCopy(wcvc);
  }
  else
  {
    vtkMatrix4x4* mcwc;
    vtkMatrix3x3* anorms;
    static_cast<vtkOpenGLActor*>(act)->GetKeyMatrices(mcwc, anorms);
    vtkMatrix4x4::Multiply4x4(mcwc, wcvc, mcvc);
  }
  if (vertexVBO && vertexVBO->GetCoordShiftAndScaleEnabled())
  {
    vtkMatrix4x4::Multiply4x4(vboShiftScale, mcvc, vbovc);
  }
  else
  {
    vbovc->DeepCopy(mcvc);
  }
  return vcdc;
}

#endif
