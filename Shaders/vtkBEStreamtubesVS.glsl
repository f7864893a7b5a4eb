// Streamtubes, vertex shader additions (BundleExplorer).
// vtkBEStreamtubesMapperHelper splices these //BE:: sections into VTK's polydata vertex
// shader: Dec and Impl after //VTK::Normal::Dec and //VTK::Normal::Impl when drawing tubes;
// PickDec and PickImpl (after //VTK::Normal::Dec, before //VTK::CustomEnd::Impl) when point
// picking draws the lines' points. VTK's own code (colors, texture coordinates, picking,
// clipping, gl_Position) stays. Varying names avoid "VSOut": VTK renames that to "GSOut" in
// the fragment shader whenever a geometry shader is present.
//BE::Dec
in vec4 beTangentMC;          // unit tangent (model coordinates); w: 1 first, 2 last point
#ifdef BE_VALUES
in vec2 beValueMC;            // (ISMI, hull distance); -1e20 where the array is missing
out vec2 beValV;
#endif
uniform mat4 beMCVC;          // VBO coordinates (VTK shifts/scales them) to view coordinates
uniform mat3 beTangentMCVC;   // model to view coordinates, for directions
out vec4 bePosV;              // view coordinates
out vec4 beTanV;              // xyz: tangent in view coordinates, w: end flags
//BE::Impl
  bePosV = beMCVC * vertexMC;
  beTanV = vec4(beTangentMCVC * beTangentMC.xyz, beTangentMC.w);
#ifdef BE_VALUES
  beValV = beValueMC;
#endif
//BE::PickDec
// Point picking draws the lines' points without the geometry shader; moved to the front of
// the tube, they are not hidden by it.
uniform mat4 beMCVC;
uniform mat4 beVCDC;
uniform float beRadius;
uniform int beParallel;
//BE::PickImpl
  {
    vec4 bePickVC = beMCVC * vertexMC;
    vec3 beToEye = beParallel != 0 ? vec3(0.0, 0.0, 1.0) : -normalize(bePickVC.xyz / bePickVC.w);
    bePickVC.xyz += 1.1 * beRadius * bePickVC.w * beToEye;
    gl_Position = beVCDC * bePickVC;
  }
