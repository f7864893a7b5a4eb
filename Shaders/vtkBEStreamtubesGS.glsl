//VTK::System::Dec
// Streamtubes geometry shader (BundleExplorer): a template in VTK's sense. VTK fills the
// //VTK:: tags (pass-through of colors, texture coordinates, clip distances, primitive ids)
// as it does for its own geometry shaders; they run once per emitted vertex inside beEmit().
// vtkBEStreamtubesMapperHelper then rewrites VTK's "x[i]" pass-through reads as
// mix(x[0], x[1], beT): beT is the emitted vertex's position along the segment (0 at the
// first point, 1 at the second, beyond them on the quad's extensions), so colors and texture
// coordinates are interpolated along the tube exactly as along the line.
//
// Input: one polyline segment (GL_LINES; VTK 9.2 draws no adjacency primitives), with per-
// vertex tangents computed on the CPU from both neighbours (the bisector of the two segment
// directions at a joint).
//
// Output: one view-oriented quad along the segment, in view coordinates, extended past each
// end by as much as the surface there can reach. The fragment shader ray-casts, through it:
//  - the segment's cylinder of radius beRadius, cut at each end by the joint's miter plane
//    (normal = the vertex tangent). Both segments at a joint cut at the same plane, so their
//    surfaces meet exactly: no gap, kink or flip, from any direction, end-on included.
//  - a sphere of radius beRadius at a polyline end (a round cap, also what a fiber seen end-on
//    shows) and at a joint that turns by more than ~40 degrees, where the miter cut would
//    grow long: there each cylinder is cut square to itself instead and the sphere fills the
//    outer wedge: the union is the swept sphere along the polyline. Spheres keep only their
//    surface outside the cylinders (caps their outer half); the two square-cut cylinders of a
//    sharp joint overlap on the inside of the turn (an inner layer if translucent).
// Four vertices per segment keep the geometry stage small (llvmpipe runs it on one thread).

//VTK::PrimID::Dec
//VTK::Color::Dec
//VTK::Normal::Dec
//VTK::Light::Dec
//VTK::TCoord::Dec
//VTK::Picking::Dec
//VTK::DepthPeeling::Dec
//VTK::Clip::Dec
//VTK::Output::Dec

layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

uniform mat4 beVCDC;
uniform float beRadius;
uniform int beParallel;

in vec4 bePosV[];
in vec4 beTanV[];
#ifdef BE_VALUES
in vec2 beValV[];
#endif

out vec3 bePlaneVC;     // position on the quad (view coordinates), on the pixel's ray
flat out vec4 bePrimA;  // first vertex (xyz), flags (w; see beFlags in the fragment shader)
flat out vec4 bePrimB;  // unit axis (xyz), length (w)
flat out vec3 beMiter0; // vertex tangents = normals of the miter planes (view coordinates)
flat out vec3 beMiter1;
#ifdef BE_VALUES
flat out vec4 beValues; // (ISMI, distance) at the first and at the second vertex
#endif

const float beTurnCos = 0.94; // cos(20 deg) between segment and vertex tangent: a sharp joint

float beT; // position along the segment of the vertex being emitted (see the header)


void beEmit(int i, vec3 posVC)
{
  //VTK::PrimID::Impl
  //VTK::Clip::Impl
  //VTK::Color::Impl
  //VTK::Normal::Impl
  //VTK::Light::Impl
  //VTK::TCoord::Impl
  //VTK::DepthPeeling::Impl
  //VTK::Picking::Impl
  bePlaneVC = posVC;
  gl_Position = beVCDC * vec4(posVC, 1.0);
  EmitVertex();
}

// How much wider than beRadius a round silhouette of that radius at c looks in perspective,
// measured in the plane through c perpendicular to the ray: d/sqrt(d*d - r*r). 0 when the
// eye is inside.
float beSilhouetteScale(vec3 c)
{
  if (beParallel != 0)
  {
    return 1.0;
  }
  float d = length(c);
  return d <= 1.001 * beRadius ? 0.0 : d / sqrt(d * d - beRadius * beRadius);
}

// A unit vector perpendicular to ray, across direction dir (any, if dir is along ray).
vec3 beAcross(vec3 dir, vec3 ray)
{
  vec3 c = cross(dir, ray);
  if (dot(c, c) < 1e-8)
  {
    c = abs(ray.x) < 0.9 ? cross(ray, vec3(1.0, 0.0, 0.0)) : cross(ray, vec3(0.0, 1.0, 0.0));
  }
  return normalize(c);
}

void main()
{
  vec3 p0 = bePosV[0].xyz / bePosV[0].w;
  vec3 p1 = bePosV[1].xyz / bePosV[1].w;
  float len = length(p1 - p0);
  float tl0 = length(beTanV[0].xyz);
  float tl1 = length(beTanV[1].xyz);
  vec3 t0 = tl0 > 0.0 ? beTanV[0].xyz / tl0 : vec3(0.0);
  vec3 t1 = tl1 > 0.0 ? beTanV[1].xyz / tl1 : vec3(0.0);
  if (len <= 0.0)
  {
    return; // a repeated point: its neighbours draw the tube
  }
  vec3 dir = (p1 - p0) / len;
  if (tl0 == 0.0)
  {
    t0 = dir;
  }
  if (tl1 == 0.0)
  {
    t1 = dir;
  }

  bool first0 = mod(beTanV[0].w, 2.0) > 0.5;
  bool last1 = beTanV[1].w > 1.5;
  float c0 = dot(dir, t0);
  float c1 = dot(dir, t1);
  bool sharp0 = c0 < beTurnCos;
  bool sharp1 = c1 < beTurnCos;
  bool sphere0 = first0 || sharp0;
  bool sphere1 = last1;

  vec3 ray0 = beParallel != 0 ? vec3(0.0, 0.0, -1.0) : normalize(p0);
  vec3 ray1 = beParallel != 0 ? vec3(0.0, 0.0, -1.0) : normalize(p1);
  float w0 = 1.01 * beRadius * beSilhouetteScale(p0); // 1% margin for rasterization
  float w1 = 1.01 * beRadius * beSilhouetteScale(p1);
  if (w0 == 0.0 || w1 == 0.0)
  {
    return; // the eye is inside the tube
  }
  // How far past an end point the surface reaches along the segment's screen direction: a
  // sphere its radius; else the end ellipse, r*|cos(axis, ray)|, plus the miter's tilt,
  // r*tan(cut angle) (sharp joints are cut square).
  float e0 = sphere0 ? w0 : w0 * (abs(dot(dir, ray0)) + (sharp0 ? 0.0 : sqrt(max(1.0 - c0 * c0, 0.0)) / c0));
  float e1 = sphere1 ? w1 : w1 * (abs(dot(dir, ray1)) + (sharp1 ? 0.0 : sqrt(max(1.0 - c1 * c1, 0.0)) / c1));

  vec3 side0 = beAcross(dir, ray0);
  vec3 side1 = beAcross(dir, ray1);
  if (dot(side0, side1) < 0.0)
  {
    side1 = -side1;
  }
  vec3 along0 = cross(ray0, side0); // the segment's direction in the view plane
  vec3 along1 = cross(ray1, side1);
  along0 = dot(along0, dir) < 0.0 ? -along0 : along0;
  along1 = dot(along1, dir) < 0.0 ? -along1 : along1;
  vec3 q0 = p0 - e0 * along0;
  vec3 q1 = p1 + e1 * along1;
  // beT of the extended ends, measured along the segment
  float tq0 = dot(q0 - p0, dir) / len;
  float tq1 = dot(q1 - p0, dir) / len;

  float flags = (sphere0 ? 1.0 : 0.0) + (sphere1 ? 2.0 : 0.0) + (sharp0 ? 4.0 : 0.0) +
    (sharp1 ? 8.0 : 0.0) + (first0 ? 16.0 : 0.0);
  bePrimA = vec4(p0, flags);
  bePrimB = vec4(dir, len);
  beMiter0 = t0;
  beMiter1 = t1;
#ifdef BE_VALUES
  beValues = vec4(beValV[0], beValV[1]);
#endif
  beT = tq0;
  beEmit(0, q0 - w0 * side0);
  beEmit(0, q0 + w0 * side0);
  beT = tq1;
  beEmit(1, q1 - w1 * side1);
  beEmit(1, q1 + w1 * side1);
  EndPrimitive();
}
