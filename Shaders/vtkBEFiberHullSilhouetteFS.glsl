//VTK::System::Dec
// Fiber Hull silhouettes: a full-viewport pass over the hull's own depth (rendered into a
// texture just before, cutaways applied). A pixel is on a silhouette where the linearised
// depth jumps between it and a neighbour up to beWidth pixels away: outer contours, folds
// and the rims of cuts. The line gets the depth of the nearer side, so fibers in front of the
// hull hide it and fibers behind do not.
in vec2 texCoord;
uniform sampler2D beDepth;
uniform vec2 beTexel;          // 1 / texture size
uniform float beWidth;         // pixels
uniform vec3 beColor;
uniform float beNear;
uniform float beFar;
uniform int beParallel;
uniform float beThreshold;     // relative depth jump
//VTK::Output::Dec

float beLinear(float d)
{
  float z = 2.0 * d - 1.0;
  if (beParallel != 0)
  {
    return 0.5 * (z * (beFar - beNear) + beFar + beNear);
  }
  return 2.0 * beNear * beFar / (beFar + beNear - z * (beFar - beNear));
}

void main()
{
  // Only the far side of a jump is marked (the background next to a contour, the farther
  // surface next to a fold), so the line is about beWidth pixels wide; it takes the nearer
  // depth. Eight directions at the full width (and at half of it for wide lines) instead of
  // the whole disc: the pass is one texture fetch per sample on a software rasterizer.
  float dc = texture(beDepth, texCoord).r;
  float lc = dc < 1.0 ? beLinear(dc) : 0.0;
  float nearest = 1.0;
  const vec2 dirs[8] = vec2[8](vec2(1.0, 0.0), vec2(-1.0, 0.0), vec2(0.0, 1.0), vec2(0.0, -1.0),
    vec2(0.7071, 0.7071), vec2(-0.7071, 0.7071), vec2(0.7071, -0.7071), vec2(-0.7071, -0.7071));
  int rings = beWidth > 1.5 ? 2 : 1;
  for (int k = 0; k < rings; ++k)
  {
    float dist = k == 0 ? beWidth : 0.5 * beWidth;
    for (int i = 0; i < 8; ++i)
    {
      float dn = texture(beDepth, texCoord + dirs[i] * dist * beTexel).r;
      if (dn >= 1.0 || dn >= dc)
      {
        continue;
      }
      // background here and hull there, or a jump larger than a slanted surface gives
      if (dc >= 1.0 || lc - beLinear(dn) > beThreshold * lc * dist)
      {
        nearest = min(nearest, dn);
      }
    }
  }
  if (nearest >= 1.0)
  {
    discard;
  }
  gl_FragData[0] = vec4(beColor, 1.0);
  // a little in front of the hull so the hull itself does not hide its own line
  gl_FragDepth = max(nearest - 1e-5, 0.0);
}
