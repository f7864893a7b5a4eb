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
  // surface next to a fold), so the line is beWidth pixels wide; it takes the nearer depth.
  float dc = texture(beDepth, texCoord).r;
  float lc = dc < 1.0 ? beLinear(dc) : 0.0;
  float nearest = 1.0;
  int r = int(ceil(beWidth));
  for (int j = -r; j <= r; ++j)
  {
    for (int i = -r; i <= r; ++i)
    {
      float d2 = float(i * i + j * j);
      if (d2 == 0.0 || d2 > beWidth * beWidth + 0.25)
      {
        continue;
      }
      float dn = texture(beDepth, texCoord + vec2(float(i), float(j)) * beTexel).r;
      if (dn >= 1.0 || dn >= dc)
      {
        continue;
      }
      // background here and hull there, or a jump larger than a slanted surface gives
      if (dc >= 1.0 || lc - beLinear(dn) > beThreshold * lc * sqrt(d2))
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
