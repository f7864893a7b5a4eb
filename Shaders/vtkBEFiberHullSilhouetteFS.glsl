//VTK::System::Dec
// Fiber Hull silhouettes: a pass over the hull's screen rectangle that reads the hull's own
// depth (rendered into a texture just before, cutaways applied). A pixel is on a silhouette
// where the linearised depth jumps between it and a neighbour up to beWidth pixels away:
// outer contours, folds and the rims of cuts. The line gets the depth of the nearer side, so
// fibers in front of the hull hide it and fibers behind do not.
// With beComposite set, the texture holds the hull's own draw (color in beHullColor) and
// this pass also writes the hull's pixels, with their depth: the hull and its silhouettes
// from one hull draw.
in vec2 texCoord;
uniform sampler2D beDepth;
uniform sampler2D beHullColor;
uniform int beComposite;
uniform sampler2D beOwnDepth;  // this rank's piece alone (the hull split across ranks)
uniform int beOwnOn;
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

// The nearest depth among the eight neighbours at distance dist: the texels a nearest-filtered
// lookup at texCoord + dist * direction reads, clamped to the texture like ClampToEdge.
const vec2 beDirs[8] = vec2[8](vec2(1.0, 0.0), vec2(-1.0, 0.0), vec2(0.0, 1.0), vec2(0.0, -1.0),
  vec2(0.7071, 0.7071), vec2(-0.7071, 0.7071), vec2(0.7071, -0.7071), vec2(-0.7071, -0.7071));
float beRingMin(vec2 size, ivec2 top, float dist, out ivec2 at)
{
  float m = 1.0;
  at = ivec2(0);
  for (int i = 0; i < 8; ++i)
  {
    ivec2 q = clamp(ivec2(floor((texCoord + beDirs[i] * dist / size) * size)), ivec2(0), top);
    float d = texelFetch(beDepth, q, 0).r;
    if (d < m)
    {
      m = d;
      at = q;
    }
  }
  return m;
}

void main()
{
  // Only the far side of a jump is marked (the background next to a contour, the farther
  // surface next to a fold), so the line is about beWidth pixels wide; it takes the nearer
  // depth. Eight directions at the full width (and at half of it for wide lines) instead of
  // the whole disc. All neighbours of a ring lie at the same distance, and the depth jump is
  // judged against the same linear depth here, so the nearest neighbour alone decides: one
  // minimum per ring instead of a test per sample.
  ivec2 size = textureSize(beDepth, 0);
  ivec2 top = size - ivec2(1);
  vec2 t = texCoord * vec2(size);
  ivec2 p = clamp(ivec2(floor(t)), ivec2(0), top);
  float dc = texelFetch(beDepth, p, 0).r;
  float lc = dc < 1.0 ? beLinear(dc) : 0.0;
  float nearest = 1.0;
  ivec2 nearAt = p;
  int rings = beWidth > 1.5 ? 2 : 1;
  for (int k = 0; k < rings; ++k)
  {
    float dist = k == 0 ? beWidth : 0.5 * beWidth;
    ivec2 at;
    float dn = beRingMin(vec2(size), top, dist, at);
    // hull there (nearer than here), and here background or a jump: a step up to the
    // neighbour beyond the threshold, and beyond what the surface's own slope gives, read on
    // the opposite side (a smooth slanted surface rises as much towards the neighbour as it
    // falls away from it on the other side; only a discontinuity does not; twice the slope,
    // so that a curved surface's change of slope is not taken for one). Without that second
    // test any threshold below the slope of a surface turned away marked the whole surface.
    if (dn < 1.0 && dn < dc && dn < nearest)
    {
      bool jump = dc >= 1.0;
      if (!jump)
      {
        float rise = lc - beLinear(dn);
        float limit = beThreshold * lc * dist;
        float dop = texelFetch(beDepth, clamp(2 * p - at, ivec2(0), top), 0).r;
        float slope = dop < 1.0 ? max(beLinear(dop) - lc, 0.0) : 0.0;
        jump = rise > limit && rise - slope > limit && rise > 2.0 * slope;
      }
      if (jump)
      {
        nearest = dn;
        nearAt = at;
      }
    }
  }
  // split across ranks: the line is this rank's where its nearer side is this rank's surface
  if (beOwnOn != 0 && nearest < 1.0 && abs(texelFetch(beOwnDepth, nearAt, 0).r - nearest) > 1e-6)
  {
    nearest = 1.0;
  }
  if (nearest >= 1.0)
  {
    if (beComposite != 0 && dc < 1.0)
    {
      gl_FragData[0] = texelFetch(beHullColor, p, 0);
      gl_FragDepth = dc;
      return;
    }
    discard;
  }
  gl_FragData[0] = vec4(beColor, 1.0);
  // a little in front of the hull so the hull itself does not hide its own line
  gl_FragDepth = max(nearest - 1e-5, 0.0);
}
