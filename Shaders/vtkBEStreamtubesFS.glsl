// Streamtubes, fragment shader additions (BundleExplorer).
// vtkBEStreamtubesMapperHelper puts each //BE:: section into VTK's polydata fragment shader:
// Dec after //VTK::Normal::Dec; PositionVC, Depth and Normal replace those tags (VTK's code for
// them is not wanted); UniformFlow goes before //VTK::UniformFlow::Impl, Color after
// //VTK::Color::Impl, Light after //VTK::Light::Impl. VTK's lighting therefore shades the
// reconstructed surface with the renderer's lights, and picking and depth peeling see the
// discards and the depth written here.
//BE::Dec
uniform float beRadius;       // tube radius (view units = world units)
uniform float beOutline;      // outline band, fraction of the radius; 0 = none
uniform int beColorCoding;    // 0 color map, 1 direction, 2 ISMI, 3 hull distance
uniform float beMaxDistance;
uniform int beHasValues;      // bit 0: ISMI uploaded, bit 1: distance uploaded
uniform vec3 beNanColor;
uniform mat4 beVCDC;
uniform int beParallel;
uniform mat3 beTangentVCMC;    // view to model coordinates, for directions
in vec3 bePlaneVC;
flat in vec4 bePrimA;
flat in vec4 bePrimB;
flat in vec3 beMiter0;
flat in vec3 beMiter1;
flat in vec4 beValues;

// Ray r(mu) = o + mu*d (d unit) against the sphere of squared radius r2 at c: true on a hit,
// with mu of the front hit (negative: towards the eye) and rim2 = (distance of the ray to c)^2
// in radii^2.
bool beSphere(vec3 o, vec3 d, vec3 c, float r2, out float mu, out float rim2)
{
  vec3 e = o - c;
  float b = dot(e, d);
  float disc = b * b - (dot(e, e) - r2); // r^2 - (distance of the ray to c)^2
  rim2 = 1.0 - disc / r2;
  mu = -b - sqrt(max(disc, 0.0));
  return disc >= 0.0;
}
//BE::PositionVC
  // Ray-cast this segment's pieces through the fragment (see the geometry shader): the
  // mitered cylinder and, where flagged, the spheres at its ends; the nearest kept hit wins.
  // Coordinates are relative to the segment (small numbers, no cancellation far from the
  // eye). Gives the surface point, normal, rim coordinate (closest distance of the ray to the
  // axis or centre, in radii: 1 on the silhouette) and the position along the segment. No
  // discard here: derivatives are taken below.
  vec3 beRay = beParallel != 0 ? vec3(0.0, 0.0, -1.0) : normalize(bePlaneVC);
  float beR2 = beRadius * beRadius;
  int beFlags = int(bePrimA.w + 0.5); // 1 sphere at p0, 2 sphere at p1, 4/8 sharp at p0/p1,
                                      // 16 p0 starts the polyline
  vec3 beP0 = bePrimA.xyz;
  vec3 beAxis = bePrimB.xyz;
  float beLen = bePrimB.w;
  vec3 beO = bePlaneVC - beP0; // the ray's origin, relative to p0
  // Neighbouring pieces overlap by this much at their shared planes: computed from different
  // end points, the two tests would otherwise both reject pixels exactly on the plane.
  float beTol = 1e-3 * beRadius;
  float beMu = 1e30;
  float beRim = 1.0;
  float beRimSmooth; // the infinite cylinder's rim, continuous across pieces: for fwidth
  vec3 beN = -beRay;
  {
    // cylinder piece: the infinite cylinder's front hit, kept between the end planes
    vec3 wp = beO - dot(beO, beAxis) * beAxis;
    vec3 dp = beRay - dot(beRay, beAxis) * beAxis;
    float a = dot(dp, dp);
    float b = dot(wp, dp);
    float dist2 = max(dot(wp, wp) - b * b / max(a, 1e-12), 0.0); // ray to axis, squared
    beRimSmooth = sqrt(dist2 / beR2);
    if (a > 1e-8 && dist2 <= beR2)
    {
      float mu = (-b - sqrt(a * (beR2 - dist2))) / a;
      vec3 h = beO + mu * beRay;
      vec3 h1 = h - beLen * beAxis;
      bool kept = dot(h, beMiter0) >= -beTol && dot(h1, beMiter1) <= beTol &&
        ((beFlags & 4) == 0 || dot(h, beAxis) >= -beTol) &&
        ((beFlags & 8) == 0 || dot(h1, beAxis) <= beTol);
      if (kept)
      {
        beMu = mu;
        beRim = sqrt(dist2 / beR2);
        beN = normalize(h - dot(h, beAxis) * beAxis);
      }
    }
  }
  if ((beFlags & 1) != 0)
  {
    // sphere at p0: a polyline start keeps its outer half; a sharp joint the wedge outside
    // both cylinders (the previous direction mirrors this one about the vertex tangent)
    float mu;
    float rim2;
    bool hit = beSphere(beO, beRay, vec3(0.0), beR2, mu, rim2);
    vec3 h = beO + mu * beRay;
    vec3 prev = 2.0 * dot(beMiter0, beAxis) * beMiter0 - beAxis;
    bool kept = hit && mu < beMu && dot(h, beAxis) <= beTol &&
      ((beFlags & 16) != 0 || dot(h, prev) >= -beTol);
    if (kept)
    {
      beMu = mu;
      beRim = sqrt(clamp(rim2, 0.0, 1.0));
      beN = h / beRadius;
    }
  }
  if ((beFlags & 2) != 0)
  {
    // sphere at p1, the polyline's end: its outer half
    float mu;
    float rim2;
    vec3 c = beLen * beAxis;
    bool hit = beSphere(beO, beRay, c, beR2, mu, rim2);
    vec3 h = beO + mu * beRay - c;
    if (hit && mu < beMu && dot(h, beAxis) >= -beTol)
    {
      beMu = mu;
      beRim = sqrt(clamp(rim2, 0.0, 1.0));
      beN = h / beRadius;
    }
  }
  bool beMiss = beMu > 1e29;
  vec3 beHit = bePlaneVC + beMu * beRay;
  float beAlong = clamp(dot(beHit - beP0, beAxis) / beLen, 0.0, 1.0);
  vec4 vertexVC = vec4(beHit, 1.0);
//BE::UniformFlow
  float beRimWidth = clamp(fwidth(beRimSmooth), 1e-4, 0.5);
//BE::Depth
  if (beMiss)
  {
    discard;
  }
  vec4 beClip = beVCDC * vec4(beHit, 1.0);
  gl_FragDepth = clamp(
    0.5 * (gl_DepthRange.diff * (beClip.z / beClip.w) + gl_DepthRange.near + gl_DepthRange.far),
    0.0, 1.0);
//BE::Color
  if (beColorCoding != 0)
  {
    vec3 beColor = beNanColor;
    if (beColorCoding == 1)
    {
      beColor = abs(normalize(beTangentVCMC * mix(beMiter0, beMiter1, beAlong)));
    }
    else if (beColorCoding == 2)
    {
      float v = mix(beValues.x, beValues.z, beAlong);
      if ((beHasValues & 1) != 0 && v > -1e19)
      {
        // ISMI classes: nearest class along the segment, so boundaries stay crisp
        float k = clamp(floor(v + 0.5), 0.0, 2.0);
        beColor = k < 0.5 ? vec3(1.0) : (k < 1.5 ? vec3(1.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0));
      }
    }
    else if (beColorCoding == 3)
    {
      float v = mix(beValues.y, beValues.w, beAlong);
      if ((beHasValues & 2) != 0 && v > -1e19)
      {
        float f = clamp(abs(v) / beMaxDistance, 0.0, 1.0);
        beColor = mix(vec3(1.0, 0.0, 0.0), vec3(1.0), f);
      }
    }
    ambientColor = ambientIntensity * beColor;
    diffuseColor = diffuseIntensity * beColor;
  }
//BE::Normal
  vec3 normalVCVSOutput = beN;
//BE::Light
  if (beOutline > 0.0)
  {
    float beEdge = 1.0 - beOutline;
    float beBand = smoothstep(beEdge - 0.5 * beRimWidth, beEdge + 0.5 * beRimWidth, beRim);
    gl_FragData[0].rgb *= 1.0 - beBand;
  }
