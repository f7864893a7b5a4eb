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
// Output: one view-oriented strip along the segment, in view coordinates, extended past each
// end by as much as the surface there can reach; by default folded towards the eye onto the
// tube (see main()), so the rasterized depth is the surface's within 0.074 radii (0.207 for
// tubes under 4 pixels in radius) and the
// fragment shader writes none (with BE_EXACT_DEPTH: a flat quad, and the fragment shader writes
// the hit's depth). The fragment shader ray-casts, through it:
//  - the segment's cylinder of radius beRadius, cut at each end by the joint's miter plane
//    (normal = the vertex tangent). Both segments at a joint cut at the same plane, so their
//    surfaces meet exactly: no gap, kink or flip, from any direction, end-on included.
//  - a sphere of radius beRadius at a polyline end (a round cap, also what a fiber seen end-on
//    shows) and at a joint that turns by more than ~40 degrees, where the miter cut would
//    grow long: there each cylinder is cut square to itself instead and the sphere fills the
//    outer wedge: the union is the swept sphere along the polyline. Spheres keep only their
//    surface outside the cylinders (caps their outer half); the two square-cut cylinders of a
//    sharp joint overlap on the inside of the turn (an inner layer if translucent).
// The geometry stage is kept small (llvmpipe runs it on one thread): one strip of 2 rows of 3
// or 5 vertices per segment, 3 or 5 strips where spheres round the ends, 4 vertices with
// BE_EXACT_DEPTH.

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
#ifdef BE_EXACT_DEPTH
layout(triangle_strip, max_vertices = 4) out;
#else
layout(triangle_strip, max_vertices = 50) out; // up to 5 strips of 2 rows of 5
#endif

uniform mat4 beVCDC;
uniform float beRadius;
uniform int beParallel;
uniform vec2 beViewport; // pixels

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
// The segment's flat outputs: outputs are undefined after each EmitVertex(), so beEmit()
// writes them again for every vertex.
vec4 beSegA;
vec4 beSegB;
vec3 beSegMiter0;
vec3 beSegMiter1;
#ifdef BE_VALUES
vec4 beSegValues;
#endif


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
  bePrimA = beSegA;
  bePrimB = beSegB;
  beMiter0 = beSegMiter0;
  beMiter1 = beSegMiter1;
#ifdef BE_VALUES
  beValues = beSegValues;
#endif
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

#ifndef BE_EXACT_DEPTH
// How far (along its ray, towards the eye) the strip's centre line at v must move to reach the
// front of the surface: the infinite cylinder of radius beRadius along dir through p0 or,
// when c.x < 1e29, the sphere of that radius at c; 0 where the ray misses (the rim). At most
// 3 radii: a segment seen nearly end-on shows only its rim, which the far cylinder hit of
// its centre would otherwise pull far forward.
float bePull(vec3 v, vec3 d, vec3 p0, vec3 dir, vec3 c)
{
  float r2 = beRadius * beRadius;
  float mu = 0.0;
  if (c.x < 1e29)
  {
    vec3 e = v - c;
    float b = dot(e, d);
    float disc = b * b - (dot(e, e) - r2);
    mu = disc > 0.0 ? -b - sqrt(disc) : 0.0;
  }
  else
  {
    vec3 o = v - p0;
    vec3 wp = o - dot(o, dir) * dir;
    vec3 dp = d - dot(d, dir) * dir;
    float a = dot(dp, dp);
    float b = dot(wp, dp);
    float dist2 = dot(wp, wp) - (a > 1e-12 ? b * b / a : 0.0);
    mu = (a > 1e-12 && dist2 < r2) ? (-b - sqrt(a * (r2 - dist2))) / a : 0.0;
  }
  return clamp(-mu, 0.0, 3.0 * beRadius);
}

vec3 beRayDir(vec3 v)
{
  return beParallel != 0 ? vec3(0.0, 0.0, -1.0) : normalize(v);
}

// The folded strip's columns: positions across it (half-widths) and depth profile. The tube's
// profile, sqrt(1 - s^2) radii in front of the axis at s half-widths from it, is replaced by
// its best piecewise-linear fit through the columns (minimax; in front at the centre and rim,
// behind in between), scaled by the centre's own pull, so a tilted tube keeps its proportions:
// 3 columns are off by at most 0.207 radii, 5 by 0.074. Each extra column is two more
// triangles over the same pixels (llvmpipe shades every triangle's pixel blocks), so tubes
// with a radius under BE_FINE_PIXELS pixels get 3 (the error stays under a pixel), wider ones
// 5.
#define BE_FINE_PIXELS 4.0
const float beS5[5] = float[5](-1.0, -0.84, 0.0, 0.84, 1.0);
const float beZ5[5] = float[5](0.07, 0.6126, 1.06, 0.6126, 0.07);
const float beS3[3] = float[3](-1.0, 0.0, 1.0);
const float beZ3[3] = float[3](0.2071, 1.2071, 0.2071);

// Radius on screen (pixels) of a tube of half-width w across side at c.
float bePixels(vec3 c, vec3 side, float w)
{
  vec4 a = beVCDC * vec4(c, 1.0);
  vec4 b = beVCDC * vec4(c + w * side, 1.0);
  return length((b.xy / b.w - a.xy / a.w) * 0.5 * beViewport);
}

// Column k of n (3 or 5) of the row at c (across side, half-width w, beT = t; pull: the
// centre's, bePull).
void beRow(vec3 c, vec3 side, float w, float t, float pull, int k, int n)
{
  beT = t;
  vec3 v = c + (n == 5 ? beS5[k] : beS3[k]) * w * side;
  beEmit(0, v - (n == 5 ? beZ5[k] : beZ3[k]) * pull * beRayDir(v));
}
#endif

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
  beSegA = vec4(p0, flags);
  beSegB = vec4(dir, len);
  beSegMiter0 = t0;
  beSegMiter1 = t1;
#ifdef BE_VALUES
  beSegValues = vec4(beValV[0], beValV[1]);
#endif
#ifdef BE_EXACT_DEPTH
  // The fragment shader writes the depth of its ray-cast hit: the quad's own depth is unused.
  beT = tq0;
  beEmit(0, q0 - w0 * side0);
  beEmit(0, q0 + w0 * side0);
  beT = tq1;
  beEmit(1, q1 - w1 * side1);
  beEmit(1, q1 + w1 * side1);
  EndPrimitive();
#else
  // The rasterized depth is the fragment's depth (no gl_FragDepth, so hidden fragments are
  // rejected before shading): the strip is folded towards the eye onto the tube's surface,
  // each vertex moved along its own ray (it stays on its pixel). Rows across the tube at the
  // extended ends q0 and q1 and, where a sphere rounds an end, at that end point and across
  // the cap too: between rows a straight cylinder's depth is linear, so two rows carry it; a
  // cap's profile runs through the body's at the end point, the sphere's at 0.8 of its reach
  // and its rim.
  vec3 noSphere = vec3(1e30);
  vec3 rc[6];
  vec3 rs[6];
  float rw[6];
  float rt[6];
  vec3 rsph[6];
  int n = 0;
  rc[n] = q0; rs[n] = side0; rw[n] = w0; rt[n] = tq0; rsph[n] = sphere0 ? p0 : noSphere; ++n;
  if (sphere0)
  {
    // a row across the cap at 0.8 of its reach: the cap's profile along the axis is fitted
    // by two chords (within 0.16 radii) instead of one (0.41)
    rc[n] = mix(p0, q0, 0.8); rs[n] = side0; rw[n] = w0; rt[n] = 0.8 * tq0; rsph[n] = p0; ++n;
    rc[n] = p0; rs[n] = side0; rw[n] = w0; rt[n] = 0.0; rsph[n] = noSphere; ++n;
  }
  if (sphere1)
  {
    rc[n] = p1; rs[n] = side1; rw[n] = w1; rt[n] = 1.0; rsph[n] = noSphere; ++n;
    rc[n] = mix(p1, q1, 0.8); rs[n] = side1; rw[n] = w1; rt[n] = mix(1.0, tq1, 0.8); rsph[n] = p1; ++n;
  }
  rc[n] = q1; rs[n] = side1; rw[n] = w1; rt[n] = tq1; rsph[n] = sphere1 ? p1 : noSphere; ++n;
  float rp[6];
  for (int r = 0; r < n; ++r)
  {
    rp[r] = bePull(rc[r], beRayDir(rc[r]), p0, dir, rsph[r]);
  }
  int cols = max(bePixels(p0, side0, w0), bePixels(p1, side1, w1)) < BE_FINE_PIXELS ? 3 : 5;
  for (int r = 0; r + 1 < n; ++r)
  {
    for (int k = 0; k < cols; ++k)
    {
      beRow(rc[r], rs[r], rw[r], rt[r], rp[r], k, cols);
      beRow(rc[r + 1], rs[r + 1], rw[r + 1], rt[r + 1], rp[r + 1], k, cols);
    }
    EndPrimitive();
  }
#endif
}
