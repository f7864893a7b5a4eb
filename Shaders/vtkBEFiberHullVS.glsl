// Fiber Hull: vertex shader pieces spliced into VTK's polydata vertex shader by
// vtkBEFiberHullMapperHelper. Sections start at "//BE::name" lines.
//BE::Dec
// model (VBO, shifted/scaled) to view coordinates, our own: VTK declares MCVCMatrix only
// in some variants
uniform mat4 beMCVC;
out vec4 beVertexVC;
#ifdef BE_OVERLAP
in float beOverlapMC;
out float beOverlapV;
#endif
//BE::Impl
  beVertexVC = beMCVC * vertexMC;
#ifdef BE_OVERLAP
  beOverlapV = beOverlapMC;
#endif
