// Streamtubes, fragment shader additions (BundleExplorer).
// vtkBEStreamtubesMapperHelper puts each //BE:: section into VTK's polydata fragment shader:
// Dec after //VTK::Normal::Dec; PositionVC, Depth and Normal replace those tags (VTK's code for
// them is not wanted); UniformFlow goes before //VTK::UniformFlow::Impl, Color after
// //VTK::Color::Impl, Light after //VTK::Light::Impl. VTK's lighting therefore shades the
// reconstructed surface with the renderer's lights, and picking and depth peeling see the
// discards and, with BE_EXACT_DEPTH, the depth written here (else the geometry shader's
// folded strip carries the surface's depth and no gl_FragDepth is written: hidden fragments
// are then rejected before this shader runs).
//BE::Dec
uniform float beRadius;       // tube radius (view units = world units)
uniform float beOutline;      // outline band, fraction of the radius; 0 = none
// BE_COLOR_CODING (defined by the mapper): 0 color map, 1 direction, 2 ISMI, 3 hull distance
uniform float beMaxDistance;
uniform int beHasValues;      // bit 0: ISMI uploaded, bit 1: distance uploaded
uniform vec3 beNanColor;
uniform vec4 beDepthZ;        // rows 2 and 3 of the view-to-clip matrix
uniform vec4 beDepthW;
uniform int beParallel;
uniform mat3 beTangentVCMC;    // view to model coordinates, for directions
in vec3 bePlaneVC;
flat in vec4 bePrimA;
flat in vec4 bePrimB;
flat in vec3 beMiter0;
flat in vec3 beMiter1;
#ifdef BE_VALUES
flat in vec4 beValues;
#endif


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
  // axis or centre, in radii: 1 on the silhouette). No discard here: derivatives are taken
  // below. (Kept lean: on llvmpipe this shader's arithmetic is a good part of the frame.)
  vec3 beRay = beParallel != 0 ? vec3(0.0, 0.0, -1.0) : normalize(bePlaneVC);
  float beR2 = beRadius * beRadius;
  int beFlags = int(bePrimA.w + 0.5); // 1 sphere at p0, 2 sphere at p1, 4/8 sharp at p0/p1,
                                      // 16 p0 starts the polyline
  vec3 beAxis = bePrimB.xyz;
  vec3 beO = bePlaneVC - bePrimA.xyz; // the ray's origin, relative to p0
  // Neighbouring pieces overlap by this much at their shared planes: computed from different
  // end points, the two tests would otherwise both reject pixels exactly on the plane.
  float beTol = 2e-2 * beRadius;
  // cylinder piece: the infinite cylinder's front hit, kept between the end planes
  float beOA = dot(beO, beAxis);
  float beDA = dot(beRay, beAxis);
  vec3 beWp = beO - beOA * beAxis; // origin and direction across the axis
  vec3 beDp = beRay - beDA * beAxis;
  float beA = max(dot(beDp, beDp), 1e-12);
  float beB = dot(beWp, beDp);
  float beDist2 = max(dot(beWp, beWp) - beB * beB / beA, 0.0); // ray to axis, squared
  float beRimSmooth = sqrt(beDist2 / beR2); // continuous across pieces: for fwidth
  float beMu = (-beB - sqrt(max(beA * (beR2 - beDist2), 0.0))) / beA;
  vec3 beHitRel = beO + beMu * beRay;
  // The piece's end planes: the joint's miter plane (normal = the vertex tangent, shared by
  // both pieces at the joint), or at a sharp joint the plane square to this segment (the
  // miter plane there would run nearly along the tube and cut a notch into it).
  vec3 beEnd0 = (beFlags & 4) != 0 ? beAxis : beMiter0;
  vec3 beEnd1 = (beFlags & 8) != 0 ? beAxis : beMiter1;
  // Signed distances of the hit from them (>= 0 inside the piece). Their ratio beF runs from
  // 0 on the first plane to 1 on the second; the pieces at a joint share that plane, so
  // anything interpolated with beF is continuous across it.
  float beD0 = dot(beHitRel, beEnd0);
  float beD1 = -dot(beHitRel - bePrimB.w * beAxis, beEnd1);
  float beF = clamp(beD0 / max(beD0 + beD1, 1e-20), 0.0, 1.0);
  // The normal: from the axis to the hit, with its component along the tangent interpolated
  // between the end planes' normals removed. On a shared miter plane (the bisector) both
  // pieces then give the same normal, so shading has no crease at joints.
  vec3 beTan = normalize(mix(beEnd0, beEnd1, beF));
  vec3 beN = beWp + beMu * beDp;
  beN = normalize(beN - dot(beN, beTan) * beTan + 1e-12 * beWp);
  bool beMiss = beDist2 > beR2 || beA < 1e-8 || beD0 < -beTol || beD1 < -beTol;
  float beRim = beRimSmooth;
  if (beMiss)
  {
    beMu = 1e30;
  }
  if ((beFlags & 3) != 0)
  {
    // One sphere test per fragment (the shader runs both sides of every branch): the end
    // sphere on this fragment's side of the segment's middle. At p0 a polyline start keeps
    // its outer half and a sharp joint the wedge outside both cylinders (the previous
    // direction mirrors this one about the vertex tangent); at p1 (a polyline end) the
    // outer half. The kept parts lie beyond the end points, so they never compete.
    bool atStart = (beFlags & 2) == 0 || ((beFlags & 1) != 0 && beOA < 0.5 * bePrimB.w);
    vec3 c = atStart ? vec3(0.0) : bePrimB.w * beAxis;
    float mu;
    float rim2;
    bool hit = beSphere(beO, beRay, c, beR2, mu, rim2);
    vec3 h = beO + mu * beRay - c;
    float side = dot(h, beAxis);
    vec3 prev = 2.0 * dot(beMiter0, beAxis) * beMiter0 - beAxis;
    bool kept = atStart ? side <= beTol && ((beFlags & 16) != 0 || dot(h, prev) >= -beTol)
                        : side >= -beTol;
    if (hit && kept && mu < beMu)
    {
      beMu = mu;
      beRim = sqrt(clamp(rim2, 0.0, 1.0));
      beN = h / beRadius;
      beHitRel = h + c;
      beF = atStart ? 0.0 : 1.0;
      beTan = atStart ? beEnd0 : beEnd1;
    }
    beMiss = beMu > 1e29;
  }
  vec3 beHit = bePrimA.xyz + beHitRel;
  vec4 vertexVC = vec4(beHit, 1.0);
//BE::UniformFlow
  float beRimWidth = clamp(fwidth(beRimSmooth), 1e-4, 0.5);
//BE::Depth
  if (beMiss)
  {
    discard;
  }
  // only z and w of the projection: beDepthZ/W are rows 2 and 3 of the view-to-clip matrix
#ifdef BE_EXACT_DEPTH
  float beNdcZ = dot(beDepthZ, vec4(beHit, 1.0)) / dot(beDepthW, vec4(beHit, 1.0));
  gl_FragDepth = clamp(
    0.5 * (gl_DepthRange.diff * beNdcZ + gl_DepthRange.near + gl_DepthRange.far), 0.0, 1.0);
#endif
//BE::Color
#if BE_COLOR_CODING != 0
  {
    float beAlong = beF; // 0 on the first joint's plane, 1 on the second's
    vec3 beColor = beNanColor;
#if BE_COLOR_CODING == 1
    beColor = abs(normalize(beTangentVCMC * beTan));
#elif BE_COLOR_CODING == 2 && defined(BE_VALUES)
    float v = mix(beValues.x, beValues.z, beAlong);
    if ((beHasValues & 1) != 0 && v > -1e19)
    {
      // ISMI classes: nearest class along the segment, so boundaries stay crisp
      float k = clamp(floor(v + 0.5), 0.0, 2.0);
      beColor = k < 0.5 ? vec3(1.0) : (k < 1.5 ? vec3(1.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0));
    }
#elif BE_COLOR_CODING == 3 && defined(BE_VALUES)
    float v = mix(beValues.y, beValues.w, beAlong);
    if ((beHasValues & 2) != 0 && v > -1e19)
    {
      float f = clamp(abs(v) / beMaxDistance, 0.0, 1.0);
      beColor = mix(vec3(1.0, 0.0, 0.0), vec3(1.0), f);
    }
#endif
    ambientColor = ambientIntensity * beColor;
    diffuseColor = diffuseIntensity * beColor;
  }
#endif
//BE::Normal
  vec3 normalVCVSOutput = beN;
//BE::Light
  if (beOutline > 0.0)
  {
    float beEdge = 1.0 - beOutline;
    float beBand = smoothstep(beEdge - 0.5 * beRimWidth, beEdge + 0.5 * beRimWidth, beRim);
    gl_FragData[0].rgb *= 1.0 - beBand;
  }
