// Fiber Hull: fragment shader pieces spliced into VTK's polydata fragment shader by
// vtkBEFiberHullMapperHelper (VTK's color, Phong lighting, picking and depth peeling code
// stay in place). Sections start at "//BE::name" lines. All parameters are uniforms, so
// moving a cutaway rebuilds nothing.
//BE::Dec
in vec4 beVertexVC;
#ifdef BE_OVERLAP
in float beOverlapV;
#endif
uniform int beMode;             // 0 none, 1 marker, 2 view centre, 3 view vector, 4 plane
uniform int beInward;           // the outer wall shows as back faces (inward-wound, mirrored)
uniform vec3 beMarkerVC;        // marker centre, view coordinates
uniform float beMarkerRadius;   // world units
uniform vec2 beFragOffset;      // gl_FragCoord.xy + offset = pixel of the whole image
uniform vec2 beViewCenter;      // viewport centre, pixels of the whole image
uniform float beViewRadius;     // pixels
uniform float beViewSmooth;     // pixels
uniform float beFacing;         // |n.v| threshold
uniform float beFacingSmooth;
uniform vec4 bePlaneVC;         // plane (unit normal, offset) in view coordinates
uniform vec3 bePlaneColor;
uniform float bePlaneWidth;     // pixels
uniform float bePlaneMaxWorld;  // cap of the outline band, view units (the placed hull's size)
uniform float beCutOpacity;
uniform float beAlphaCut;       // drop fragments fainter than this (silhouette depth pass)
uniform int beDither;           // screen-door instead of blended partial opacity
uniform int beLayer;            // 0 every fragment, 1 only opaque ones, 2 only translucent ones
uniform int beFarOn;            // cut folds: only the far wall is spared by the view cuts
uniform sampler2D beFarDepth;   // the hull's farthest depth per pixel
uniform vec2 beFarOffset;       // gl_FragCoord.xy + offset = its texel
const float beBayer[16] = float[16](0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0,
                                    3.0, 11.0, 1.0, 9.0, 15.0, 7.0, 13.0, 5.0);
uniform int beParallel;
uniform int beMarkOverlap;
uniform vec3 beOverlapColor;
uniform float beOverlapOpacity;
uniform float beOverlapWidth;   // pixels
uniform float beOverlapMax;     // cap of its band, data units (the Overlap array's)
//BE::UniformFlow
  // derivatives before any discard, and only for the mode that needs them (a branch on a
  // uniform is uniform control flow, so the derivatives stay defined)
  float bePlaneDist = 0.0;
  float bePlaneFw = 0.0;
  if (beMode == 4)
  {
    bePlaneDist = dot(bePlaneVC.xyz, beVertexVC.xyz) + bePlaneVC.w;
    bePlaneFw = fwidth(bePlaneDist);
  }
#ifndef BE_NORMALVC
  vec3 beFaceN = vec3(0.0, 0.0, 1.0);
  if (beMode == 3)
  {
    beFaceN = normalize(cross(dFdx(beVertexVC.xyz), dFdy(beVertexVC.xyz)));
  }
#endif
#ifdef BE_OVERLAP
  float beOv = beOverlapV;
  float beOvFw = 0.0;
  if (beMarkOverlap != 0)
  {
    beOvFw = fwidth(beOv);
  }
#endif
//BE::Clip
  // beKeep: 1 where the hull stays, 0 where a cutaway removes it; beEdge: 1 on an outline
  float beKeep = 1.0;
  int beEdge = 0;
  // the wall the view cuts act on: the outer (front-facing) wall, and with beFarOn every
  // back face in front of the far wall too (the inner sides of the near wall's folds). Those
  // are removed where the cut passes half opacity, neither faded nor drawn with
  // CutawayOpacity: they lie behind the outer wall's fade, and the blended route then still
  // draws the outer wall alone. (The far depth's texels outside the hull's, or the view
  // circle's, square are stale; nothing there is cut.)
  bool beOuter = gl_FrontFacing != (beInward != 0); // (a fragment of the outer wall)
  bool beCutWall = beOuter;
  if (beFarOn != 0 && !beOuter && (beMode == 2 || beMode == 3))
  {
    ivec2 q = clamp(ivec2(gl_FragCoord.xy + beFarOffset), ivec2(0), textureSize(beFarDepth, 0) - 1);
    beCutWall = gl_FragCoord.z < texelFetch(beFarDepth, q, 0).r - 1e-6;
  }
  if (beMode == 1)
  {
    beKeep = distance(beVertexVC.xyz, beMarkerVC) < beMarkerRadius ? 0.0 : 1.0;
  }
  else if (beMode == 2 && beCutWall)
  {
    // only the wall facing the viewer: the far wall stays, seen from inside through the cut
    float r = length(gl_FragCoord.xy + beFragOffset - beViewCenter);
    beKeep = beViewSmooth > 0.0 ? smoothstep(beViewRadius, beViewRadius + beViewSmooth, r)
                                : step(beViewRadius, r);
    if (!beOuter)
    {
      beKeep = step(0.5, beKeep); // (folds: removed or kept, never partly, see beCutWall)
    }
  }
  else if (beMode == 4)
  {
    beKeep = bePlaneDist > 0.0 ? 0.0 : 1.0;
    if (bePlaneDist <= 0.0 && -bePlaneDist < min(bePlaneWidth * bePlaneFw, bePlaneMaxWorld))
    {
      beEdge = 1;
    }
  }
  // (a fold's inner side is removed outright, whatever CutawayOpacity: see beCutWall)
  float beAlpha = mix(beOuter ? beCutOpacity : 0.0, 1.0, beKeep);
#ifdef BE_OVERLAP
  if (beMarkOverlap != 0 && beOverlapV < 1e19)
  {
    // (capped like the plane's outline: where the surface turns away fwidth explodes, and
    // the band would reach far from the outline, specks along the contour)
    float band = min(beOverlapWidth * beOvFw, beOverlapMax);
    if (abs(beOv) < band && beKeep > 0.0)
    {
      beEdge = 2;
    }
    else if (beOv < 0.0)
    {
      beAlpha *= beOverlapOpacity;
    }
  }
#endif
  if (beEdge == 0 && (beAlpha <= 0.0 || beAlpha < beAlphaCut) && beMode != 3)
  {
    discard;
  }
//BE::Layer
  // after VTK's normal, before its lighting: the view-vector cutaway (it needs the normal),
  // then which fragments this draw keeps, so a dropped fragment costs no shading
  if (beEdge == 0)
  {
    if (beMode == 3 && beCutWall)
    {
      // the outer side of the hull only (normals point outward): the inner wall seen through
      // the see-through part stays opaque
#ifdef BE_NORMALVC
      vec3 beN = normalize(normalVCVSOutput); // (VTK's: interpolated point normals)
#else
      vec3 beN = beFaceN;
#endif
      vec3 beV = beParallel != 0 ? vec3(0.0, 0.0, 1.0) : normalize(-beVertexVC.xyz);
      float facing = abs(dot(beN, beV));
      float lo = max(beFacing - beFacingSmooth, 0.0);
      float cut = beFacing > lo ? smoothstep(lo, beFacing, facing) : step(beFacing, facing);
      if (!beOuter)
      {
        cut = step(0.5, cut); // (folds: removed or kept, never partly, see beCutWall)
      }
      beAlpha *= mix(1.0, beOuter ? beCutOpacity : 0.0, cut);
      // as in the other cuts, what is cut away completely leaves no fragment (no layer for
      // depth peeling to peel)
      if (beAlpha <= 0.0 || beAlpha < beAlphaCut)
      {
        discard;
      }
    }
    // the blended route draws the opaque fragments in the opaque pass and the partly
    // transparent ones after it (vtkBEFiberHullSilhouetteMapper::RenderBlended)
    if (beLayer != 0 && (beDither == 0 || beAlphaCut > 0.0))
    {
      float beFinal = opacity * beAlpha;
      if ((beLayer == 1 && beFinal < 1.0) || (beLayer == 2 && beFinal >= 1.0))
      {
        discard;
      }
    }
  }
  else if (beLayer == 2)
  {
    discard; // outlines are opaque
  }
//BE::Light
  // after VTK's lighting: the outline colors and the cutaways' opacity
  if (beEdge == 1)
  {
    gl_FragData[0].rgb = bePlaneColor;
  }
  else if (beEdge == 2)
  {
    gl_FragData[0].rgb = beOverlapColor;
  }
  else if (beDither != 0 && beAlphaCut <= 0.0)
  {
    // ordered dither: keep the fragment where its opacity beats the pixel's threshold
    ivec2 q = ivec2(mod(gl_FragCoord.xy, 4.0));
    if (beAlpha < (beBayer[q.y * 4 + q.x] + 0.5) / 16.0)
    {
      discard;
    }
  }
  else
  {
    gl_FragData[0].a *= beAlpha;
  }
