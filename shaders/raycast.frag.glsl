#version 300 es
// The volume ray caster: one ray per fragment, front to back with early ray
// termination (eq. 2.3), or MIP (2.6.3), with the focus+context effects
// evaluated per sample from their formulas, or read from the three effect
// LUTs of 6.8. The image model is the one of src/core/ReferenceRenderer.h,
// which renders the same in double.
//
// Variants (#defines): VF_EFFECTS_DIRECT evaluates the effects' formulas
// (the product: no fetches), VF_EFFECTS reads the effect LUTs, VF_HIGHLIGHT (with
// either) tints by the highlight, VF_SHADING lights every composited sample
// (core/Shading.h, through the mapping's Jacobian; VF_GRADIENT_TEXTURE with
// it reads the gradients from packGradients' texture), VF_MIP makes a MIP,
// VF_VOLUME_HALF reads the R16F fallback volume, VF_LIMIT only
// fetches the volume along the same rays (the benchmark's "limit" row),
// VF_COUNT_SAMPLES writes the number of samples each ray took instead of
// its colour (r + 256 g + 65536 b, for tests and the benchmark), and
// VF_COUNT_FETCHES=VF_FETCH_<KIND> the number of that kind's texture fetches
// (below; render/ShaderProgram.h, FetchKind), one kind per pass so that the
// 24 bits hold it.
#include "volume-sampling.glsl"

// The kinds of texture fetch, by what the fetch is for (DESIGN.md: work is
// counted in samples and fetches per pixel). Every texture(), texelFetch()
// and textureLod() of the 3D view is counted at its call site by
// countFetches(KIND, N), where it executes: a fetch a branch skips is not
// counted, though llvmpipe's SIMD lanes may run it masked.
#define VF_FETCH_VOLUME 1      // a sample's own voxel read (huAt of classifiedSample, the limit shader)
#define VF_FETCH_GRADIENT 2    // shading's gradient: six neighbours' huAt, or the gradient texture
#define VF_FETCH_EFFECT_LUT 3  // uEffectX/Y/Z: at segment ends (effectAt) and for the Jacobian
#define VF_FETCH_JACOBIAN 4    // uSlopeX/Y/Z, the slopes the Jacobian reads
#define VF_FETCH_TRANSFER 5    // uVolumeLut or uColourLut (classify), a MIP's leap test included
#define VF_FETCH_BODY_MASK 6   // uBody
#define VF_FETCH_LEAP_GRID 7   // uEmptySpace, uBlockMax, uLeapGridBounds
#ifdef VF_COUNT_FETCHES
#ifdef VF_COUNT_SAMPLES
#error "VF_COUNT_SAMPLES and VF_COUNT_FETCHES both write the colour; count one per pass."
#endif
int gFetches = 0;
// The kind is a constant, so each call folds to the addition or to nothing.
#define countFetches(kind, n) if ((kind) == VF_COUNT_FETCHES) gFetches += (n)
#else
// Off, the product's shader: nothing is added.
#define countFetches(kind, n)
#endif

uniform sampler2D uColourLut;   // N x 1 RGBA: grey of the colour ramp, opacity (MIP)
uniform sampler2D uVolumeLut;   // N x 1 RGBA: colour and opacity (core/RenderPreset.h, classifyVolume)

uniform vec2 uViewport;
uniform bool uPerspective;
uniform vec3 uEye;              // orthographic: the image plane's centre, behind the scene
uniform vec3 uForward;
uniform vec3 uRight;            // scaled by the image plane's half width
uniform vec3 uUp;               // scaled by the image plane's half height
uniform mat4 uLpsToTexture;
uniform mat3 uTextureToMm;
uniform vec3 uCropMin;
uniform vec3 uCropMax;
uniform vec3 uVisibleMin;       // empty space skipping: outside it nothing shows
uniform vec3 uVisibleMax;
uniform float uStepMm;
uniform float uOpacityUnitMm;
uniform float uEarlyTermination;
uniform bool uAdaptiveStep;
uniform int uGridUnits;
uniform bool uJitter;           // per-pixel start of the sample grid (rayStartJitter)
uniform float uRefineOpacity;   // segments more opaque than this are refined; > 1: never
uniform int uRefinePieces;      // 1 to 16         // kAdaptiveSubdivision: segment ends lie on step / uGridUnits
uniform vec2 uHuToLut;          // lut coordinate = hu * x + y
uniform float uColourLutSize;
uniform float uEffectLutSize;
// core/FocusContext.h: the effects' [0,1] spans the crop box (domain), so
// LUTs are read at (x - uEffectMin) / uEffectSize and offsets scale back.
uniform vec3 uEffectMin;
uniform vec3 uEffectSize;
uniform vec3 uHighlightColour;
// render/VolumeRenderer.h, EffectSupport: outside the mapping's and the
// highlight's boxes and inside the unattenuated one the LUTs read the
// identity, and a sample skips its three fetches (on a GPU: llvmpipe runs
// every branch of the loop, taken or not; bench/render/README.md).
uniform vec3 uMappingMin;
uniform vec3 uMappingMax;
uniform vec3 uHighlightMin;
uniform vec3 uHighlightMax;
uniform vec3 uUnattenuatedMin;
uniform vec3 uUnattenuatedMax;
// core/EmptySpaceMap.h, subBlockLeapCodes: per sub-block of uSubBlockVoxels
// voxels, 0 if it can show anything (kInsideBody if it can and no point in
// it reads a body-mask cell outside the body), 1 if it cannot but its block
// (of uBlockVoxels) can, 1 + D if its block is D >= 1 blocks (Chebyshev)
// from the nearest block that can. The ray leaps over the full steps whose
// samples stay in the sub-block, or in the cube of blocks within D - 1 of
// its block, which are all transparent.
// A MIP leaps over a block (D = 1) whose largest HU (uBlockMax.r) classifies
// no brighter than the brightest sample so far; uBlockMax.g is 1 where no
// point in the block reads a body-mask cell outside the body.
uniform bool uLeap;
uniform highp usampler3D uEmptySpace;
uniform highp isampler3D uBlockMax;
uniform ivec3 uBlocks;
uniform vec3 uBlockVoxels;
uniform ivec3 uSubBlocks;
uniform vec3 uSubBlockVoxels;
uniform vec3 uVoxels;
// core/EffectLut.h, originalSpeedBound: how fast the original point can move
// per unit of displayed motion (the identity without a mapping); with it
// diagonal, each original axis moves the ray's way (the mappings are
// monotone) and the leap may use the room ahead only.
uniform mat3 uLeapSpeed;
// core/DisplayedBlockGrid.h: with a separable mapping (not the volume lens)
// the sub-block boundaries' displayed places, (up, down) per boundary in
// texel (k, axis); a leap then goes exactly as far as the empty cube is
// displayed, instead of by the speed bound.
uniform bool uLeapGrid;
uniform highp sampler2D uLeapGridBounds;
// core/BodyMask.h: per cell of uBodyCellVoxels voxels, 1 inside the body;
// a sample outside it (the table, the head holder) shows nothing.
uniform bool uBodyMask;
uniform highp sampler3D uBody;
uniform vec3 uBodyCellVoxels;
const uint kInsideBody = 255u;  // core/EmptySpaceMap.h, kLeapCodeInsideBody
uniform bool uLeapAhead;
const float kLeapSlackVoxels = 0.5 - 1.0 / 64.0;
#if defined(VF_EFFECTS) || defined(VF_EFFECTS_DIRECT)
// A full step may be cut into segments whose samples lie anywhere in it.
const float kLeapMidpoint = 0.0;
#else
// A full step is one segment, sampled at its midpoint only: a leap may skip
// every step whose midpoint is within reach.
const float kLeapMidpoint = 0.5;
#endif

#ifdef VF_EFFECTS_DIRECT
// The effects evaluated per sample from their formulas (core/AxisMapping.cpp,
// Attenuation.cpp, Highlighting.cpp) instead of the LUTs: ALU for the three
// fetches per point and the six more per lit sample. Per axis:
uniform int uMappingKind;        // 0 none, 1 bifocal, 2 fisheye, 3 volume lens
uniform vec4 uAxisFocus[3];      // centre, focusMin, focusMax, fisheye distortion
uniform vec4 uAxisDisplayed[3];  // displayedMin, displayedMax, magnificationMinus, magnificationPlus
uniform vec2 uAxisLens[3];       // lensMin, lensMax
uniform int uAttenuationMode;    // 0 off, 1 distance, 2 viewpoint
uniform int uAttenuationPower;   // 1 linear, 2 quadratic, 3 cubic
uniform float uViewpointPower;
uniform float uRegionFraction;
uniform vec3 uGaze;
uniform int uHighlightMode;      // 0 off, 1 fall-off, 2 restricted to the focus
uniform int uHighlightPower;
#endif

#ifdef VF_SHADING
// core/Shading.h: under VF_EFFECTS the slopes of the effect LUTs' offset and
// mask channels (EffectLut::slopes) give the mapping's Jacobian, the
// lighting the rest.
uniform sampler2D uSlopeX;
uniform sampler2D uSlopeY;
uniform sampler2D uSlopeZ;
uniform vec4 uLighting;         // ambient, diffuse, specular, specular power
uniform vec2 uShadingGate;      // HU/mm where shading starts and is full
#ifdef VF_GRADIENT_TEXTURE
uniform highp sampler3D uGradient;  // core/Shading.h, packGradients: HU per voxel
#endif
#endif

out vec4 fragColour;

// Texel i of an N-texel LUT holds x = i / (N - 1): x = 0 and 1 sit on the
// first and last texel centres (core/EffectLut.h, lutTextureCoordinate):
// the coordinate is x * (N - 1) / N + 0.5 / N.
vec2 lutCoordinateMap(float n) {
    return vec2((n - 1.0) / n, 0.5 / n);
}

// Loop invariants that the loop would otherwise recompute per sample (the
// compiler does not hoist them): set once per fragment in main().
vec2 gColourLutMap;
vec2 gEffectLutMap;
vec3 gEffectInverseSize;

struct Effect {
    vec3 original;
    float attenuation;
    float highlight;
};

#ifdef VF_EFFECTS_DIRECT
// The segment [d0, d1] -> [o0, o1] of a piecewise linear map that holds x:
// its value at x and its slope (a knot takes the slope of the segment that
// ends there).
vec2 segmentMap(float x, float d0, float d1, float o0, float o1) {
    return vec2(o0 + clamp((x - d0) / (d1 - d0), 0.0, 1.0) * (o1 - o0), (o1 - o0) / (d1 - d0));
}

// core/AxisMapping.cpp: the bifocal's inverse and its slope.
vec2 bifocalInverse(int a, float x) {
    float c = uAxisFocus[a].x;
    float dMin = uAxisDisplayed[a].x;
    float dMax = uAxisDisplayed[a].y;
    // Knots (0,0) (dMin,fMin) (c,c) (dMax,fMax) (1,1); empty segments skipped.
    if (x <= dMin && dMin > 0.0) return segmentMap(x, 0.0, dMin, 0.0, uAxisFocus[a].y);
    if (x <= c && c > dMin) return segmentMap(x, dMin, c, uAxisFocus[a].y, c);
    if (x <= dMax && dMax > c) return segmentMap(x, c, dMax, c, uAxisFocus[a].z);
    if (1.0 > dMax) return segmentMap(x, dMax, 1.0, uAxisFocus[a].z, 1.0);
    return vec2(1.0, 0.0);
}

// The fisheye's inverse (eq. 5.2 solved for the original) and its slope.
vec2 fisheyeInverse(int a, float x) {
    float xf = uAxisFocus[a].x;
    float d = uAxisFocus[a].w;
    if (x <= xf) {
        float den = xf + d * x;
        return den > 0.0 ? vec2(xf * x * (1.0 + d) / den, xf * xf * (1.0 + d) / (den * den)) : vec2(x, 1.0);
    }
    float u = 1.0 - x;
    float uf = 1.0 - xf;
    float den = uf + d * u;
    return den > 0.0 ? vec2(1.0 - uf * u * (1.0 + d) / den, uf * uf * (1.0 + d) / (den * den)) : vec2(x, 1.0);
}

// The lens weight (core/AxisMapping.h, mappingMask) and its slope.
vec2 lensWeight(int a, float x) {
    bool low = x < uAxisFocus[a].x;
    float inner = low ? uAxisDisplayed[a].x : uAxisDisplayed[a].y;
    float outer = low ? uAxisLens[a].x : uAxisLens[a].y;
    float fromInner = low ? inner - x : x - inner;
    if (fromInner <= 0.0) return vec2(1.0, 0.0);
    float ring = low ? inner - outer : outer - inner;
    if (fromInner >= ring) return vec2(0.0);
    float lambda = fromInner / ring;
    float w = 1.0 - lambda * lambda;
    // dw/dx = -4 lambda (1 - lambda^2) dlambda/dx, dlambda/dx = -+1 / ring.
    return vec2(w * w, 4.0 * lambda * w / ring * (low ? 1.0 : -1.0));
}

// 6.8's offset and mask channels of axis a at displayed x (domain [0, 1]),
// and their slopes d/dx (core/FocusContext.h, axisSlopes): what the LUTs'
// two textures hold, from the formulas.
vec4 offsetAndMask(int a, float x) {
    bool inside = x > 0.0 && x < 1.0;
    if (uMappingKind == 3) {
        vec2 w = lensWeight(a, x);
        if (!inside) return vec4(0.0, w.x, 0.0, w.y);
        float c = uAxisFocus[a].x;
        float k = 1.0 - 1.0 / (x < c ? uAxisDisplayed[a].z : uAxisDisplayed[a].w);
        return vec4(w.x * (x - c) * k, w.x, (w.y * (x - c) + w.x) * k, w.y);
    }
    if (uMappingKind == 0 || !inside) return vec4(0.0, 1.0, 0.0, 0.0);
    vec2 inverse = uMappingKind == 1 ? bifocalInverse(a, x) : fisheyeInverse(a, x);
    bool clamped = inverse.x <= 0.0 || inverse.x >= 1.0;
    return vec4(x - clamp(inverse.x, 0.0, 1.0), 1.0, clamped ? 0.0 : 1.0 - inverse.y, 0.0);
}

float attenuationRamp(float fromEdge, float edgeToFocus) {
    float span = (1.0 - uRegionFraction) * edgeToFocus;
    if (!(span > 0.0)) return fromEdge < edgeToFocus ? 0.0 : 1.0;
    return clamp((fromEdge - uRegionFraction * edgeToFocus) / span, 0.0, 1.0);
}

float axisAttenuation(int a, float x) {
    float lo = uAxisDisplayed[a].x;
    float hi = uAxisDisplayed[a].y;
    if (uAttenuationMode == 0 || (x >= lo && x <= hi)) return 1.0;
    bool low = x < lo;
    float r = low ? attenuationRamp(x, lo) : attenuationRamp(1.0 - x, 1.0 - hi);
    if (uAttenuationMode == 1) {
        float v = r;
        for (int i = 1; i < 3; ++i) if (i < uAttenuationPower) v *= r;
        return v;
    }
    float gaze = uGaze[a];
    bool facesViewer = low ? gaze < 0.0 : gaze > 0.0;
    if (!facesViewer) return 1.0;
    float g = min(abs(gaze), 1.0);
    return clamp(pow(max((1.0 - g) + r * g, 0.0), uViewpointPower), 0.0, 1.0);
}

float axisHighlight(int a, float x) {
    if (uHighlightMode == 0) return 0.0;
    float lo = uAxisDisplayed[a].x;
    float hi = uAxisDisplayed[a].y;
    if (uHighlightMode == 2) return (x >= lo && x <= hi && hi > lo) ? 1.0 : 0.0;
    float base = max(1.0 - 2.0 * abs(uAxisFocus[a].x - x), 0.0);
    float v = base;
    for (int i = 1; i < 3; ++i) if (i < uHighlightPower) v *= base;
    return v;
}
#endif

// The ray's parameter intervals inside the support boxes, set per ray.
vec2 gMappingSpan;
vec2 gHighlightSpan;
vec2 gUnattenuatedSpan;

bool inSpan(float s, vec2 span) {
    return s >= span.x && s <= span.y;
}

Effect effectAt(vec3 x, float s) {
#if defined(VF_EFFECTS) || defined(VF_EFFECTS_DIRECT)
    if (!inSpan(s, gMappingSpan) && !inSpan(s, gHighlightSpan) && inSpan(s, gUnattenuatedSpan)) {
        return Effect(clamp(x, 0.0, 1.0), 1.0, 0.0);
    }
#endif
#if defined(VF_EFFECTS_DIRECT)
    vec3 xd = (x - uEffectMin) * gEffectInverseSize;
    vec2 mx = offsetAndMask(0, xd.x).xy;
    vec2 my = offsetAndMask(1, xd.y).xy;
    vec2 mz = offsetAndMask(2, xd.z).xy;
    vec3 disp = vec3(mx.x * my.y * mz.y, my.x * mx.y * mz.y, mz.x * mx.y * my.y);
    float attenuation = axisAttenuation(0, xd.x) * axisAttenuation(1, xd.y) * axisAttenuation(2, xd.z);
    float highlight = axisHighlight(0, xd.x) * axisHighlight(1, xd.y) * axisHighlight(2, xd.z);
    return Effect(clamp(x - disp * uEffectSize, uEffectMin, uEffectMin + uEffectSize), attenuation, highlight);
#elif defined(VF_EFFECTS)
    // 6.8 steps 1-6.
    vec3 u = (x - uEffectMin) * gEffectInverseSize * gEffectLutMap.x + gEffectLutMap.y;
    vec4 ex, ey, ez;
    countFetches(VF_FETCH_EFFECT_LUT, 3);
    effectTexels(u, ex, ey, ez);
    vec3 disp = vec3(ex.r * ey.g * ez.g, ey.r * ex.g * ez.g, ez.r * ex.g * ey.g);
    vec2 attenuationHighlight = ex.ba * ey.ba * ez.ba;
    return Effect(clamp(x - disp * uEffectSize, uEffectMin, uEffectMin + uEffectSize), attenuationHighlight.x,
                  attenuationHighlight.y);
#else
    return Effect(x, 1.0, 0.0);
#endif
}

// The body-mask cell the original point t looks up.
ivec3 bodyCell(vec3 t) {
    return clamp(ivec3(floor(t * uVoxels / uBodyCellVoxels)), ivec3(0), textureSize(uBody, 0) - 1);
}

// The voxels (inclusive) of the sub-block whose leap code leapLanding read
// last, when that code is kInsideBody (MIP: of the block it read, when that
// is marked inside); otherwise none (max < 0). Every cell overlapping them
// is inside (core/EmptySpaceMap.h, BlockRanges::insideBody), so the test is
// on the sample's cell itself, not on which sub-block its point rounds into.
ivec3 gInsideVoxelsMin = ivec3(0);
ivec3 gInsideVoxelsMax = ivec3(-1);

bool outsideBody(vec3 t) {
    ivec3 cell = bodyCell(t);
    ivec3 cellVoxels = ivec3(uBodyCellVoxels);
    ivec3 first = cell * cellVoxels;
    if (all(lessThanEqual(first, gInsideVoxelsMax)) && all(greaterThanEqual(first + cellVoxels - 1, gInsideVoxelsMin)))
        return false;
    // R8 of the mask's bytes 0 and 1: 1 reads 1 / 255.
    countFetches(VF_FETCH_BODY_MASK, 1);
    return texelFetch(uBody, cell, 0).r < 0.5 / 255.0;
}

vec4 classify(float hu) {
    float u = clamp(hu * uHuToLut.x + uHuToLut.y, 0.0, 1.0);
    countFetches(VF_FETCH_TRANSFER, 1);
#ifdef VF_MIP
    return textureLod(uColourLut, vec2(u * gColourLutMap.x + gColourLutMap.y, 0.5), 0.0);
#else
    return textureLod(uVolumeLut, vec2(u * gColourLutMap.x + gColourLutMap.y, 0.5), 0.0);
#endif
}

// core/ReferenceRenderer.h, rayStartJitter: interleaved gradient noise in
// 24-bit fixed point; uint arithmetic wraps modulo 2^32 as the C++ does, so
// both renderers move the same ray by the same, exactly representable amount.
float rayStartJitter() {
    uvec2 p = uvec2(gl_FragCoord.xy);
    uint m = (p.x * 1125906u + p.y * 97930u) & 0xFFFFFFu;
    return float((m * 13564u) >> 8u) / 16777216.0;
}

float nonZero(float v) {
    return abs(v) < 1e-12 ? 1e-12 : v;
}

// The parameter interval of the ray t = o + d s inside a box (slab test);
// empty (x > y) when it misses or the box is empty.
vec2 boxSpan(vec3 o, vec3 inverse, vec3 lo, vec3 hi) {
    vec3 a = (lo - o) * inverse;
    vec3 b = (hi - o) * inverse;
    vec3 near = min(a, b);
    vec3 far = max(a, b);
    if (any(greaterThan(lo, hi))) return vec2(1.0, -1.0);
    return vec2(max(max(near.x, near.y), near.z), min(min(far.x, far.y), far.z));
}

// How far along the ray (mm) from displayed point x its samples stay within
// the empty cube [lo, hi] (voxels) of the original volume and the slack
// past it (core/DisplayedBlockGrid.h): a block's range holds every voxel a
// trilinear sample within half a voxel of the block reads, less 1/64 voxel
// for 8-bit subtexel positions and float rounding. The mappings are
// monotone, so each axis has room the ray's way only.
float gridReach(vec3 lo, vec3 hi, vec3 x, vec3 d) {
    vec3 ahead = step(0.0, d);
    ivec3 k = clamp(ivec3(round(mix(lo, hi, ahead) / uSubBlockVoxels)), ivec3(0), uSubBlocks);
    countFetches(VF_FETCH_LEAP_GRID, 3);
    vec2 bx = texelFetch(uLeapGridBounds, ivec2(k.x, 0), 0).rg;
    vec2 by = texelFetch(uLeapGridBounds, ivec2(k.y, 1), 0).rg;
    vec2 bz = texelFetch(uLeapGridBounds, ivec2(k.z, 2), 0).rg;
    vec3 room = mix(x - vec3(bx.y, by.y, bz.y), vec3(bx.x, by.x, bz.x) - x, ahead);
    vec3 reach = room / max(abs(d), 1e-12);
    return min(min(reach.x, reach.y), reach.z);
}

// The same from original point p (voxels) by originalSpeedBound: the volume
// lens' masks move an original axis with all three displayed ones.
float speedReach(vec3 lo, vec3 hi, vec3 p, vec3 d, vec3 inverseLeapSpeed) {
    vec3 room = uLeapAhead ? mix(p - lo, hi - p, step(0.0, d)) : min(p - lo, hi - p);
    vec3 reach = (room + kLeapSlackVoxels) * inverseLeapSpeed;
    return min(min(reach.x, reach.y), reach.z);
}

#ifdef VF_SHADING
vec3 gToViewer;       // the headlight's direction, LPS
mat3 gTextureToLpsT;  // A^T: a texture-space gradient to HU per mm

// core/ReferenceRenderer.h, centralGradient: one voxel either side, or
// its filtered voxel values from the precomputed texture.
vec3 centralGradient(vec3 t) {
#ifdef VF_GRADIENT_TEXTURE
    countFetches(VF_FETCH_GRADIENT, 1);
    return textureLod(uGradient, t, 0.0).rgb * uVoxels;
#else
    countFetches(VF_FETCH_GRADIENT, 6);
    vec3 h = 1.0 / uVoxels;
    vec3 g = vec3(huAt(t + vec3(h.x, 0.0, 0.0)) - huAt(t - vec3(h.x, 0.0, 0.0)),
                  huAt(t + vec3(0.0, h.y, 0.0)) - huAt(t - vec3(0.0, h.y, 0.0)),
                  huAt(t + vec3(0.0, 0.0, h.z)) - huAt(t - vec3(0.0, 0.0, h.z)));
    return g * 0.5 * uVoxels;
#endif
}

// core/FocusContext.h, combineJacobian at displayed x: from the formulas,
// or read from the LUTs.
mat3 mappingJacobian(vec3 x, float s) {
    mat3 j = mat3(1.0);
#if defined(VF_EFFECTS) || defined(VF_EFFECTS_DIRECT)
    if (!inSpan(s, gMappingSpan)) return j;
#ifdef VF_EFFECTS_DIRECT
    vec3 xd = (x - uEffectMin) * gEffectInverseSize;
    vec4 mx = offsetAndMask(0, xd.x);
    vec4 my = offsetAndMask(1, xd.y);
    vec4 mz = offsetAndMask(2, xd.z);
    vec3 offset = vec3(mx.x, my.x, mz.x);
    vec3 mask = vec3(mx.y, my.y, mz.y);
    vec3 offsetSlope = vec3(mx.z, my.z, mz.z);
    vec3 maskSlope = vec3(mx.w, my.w, mz.w);
#else
    vec3 u = (x - uEffectMin) * gEffectInverseSize * gEffectLutMap.x + gEffectLutMap.y;
    vec4 ex, ey, ez;
    countFetches(VF_FETCH_EFFECT_LUT, 3);
    effectTexels(u, ex, ey, ez);
    countFetches(VF_FETCH_JACOBIAN, 3);
    vec2 dx = textureLod(uSlopeX, vec2(u.x, 0.5), 0.0).rg;
    vec2 dy = textureLod(uSlopeY, vec2(u.y, 0.5), 0.0).rg;
    vec2 dz = textureLod(uSlopeZ, vec2(u.z, 0.5), 0.0).rg;
    vec3 offset = vec3(ex.r, ey.r, ez.r);
    vec3 mask = vec3(ex.g, ey.g, ez.g);
    vec3 offsetSlope = vec3(dx.x, dy.x, dz.x);
    vec3 maskSlope = vec3(dx.y, dy.y, dz.y);
#endif
    vec3 size = uEffectSize;
    for (int a = 0; a < 3; ++a) {
        int b = a == 2 ? 0 : a + 1;
        int c = a == 0 ? 2 : a - 1;
        j[a][a] = 1.0 - offsetSlope[a] * mask[b] * mask[c];
        j[b][a] = -(size[a] / size[b]) * offset[a] * maskSlope[b] * mask[c];
        j[c][a] = -(size[a] / size[c]) * offset[a] * maskSlope[c] * mask[b];
    }
#endif
    return j;
}

// core/Shading.h, shade: the sample at `original`, displayed at ray
// parameter s (point xd).
vec3 shade(vec3 rgb, vec3 original, vec3 xd, float s) {
    vec3 g = centralGradient(original);
    float w = smoothstep(uShadingGate.x, uShadingGate.y, length(gTextureToLpsT * g));
    vec3 n = gTextureToLpsT * (transpose(mappingJacobian(xd, s)) * g);
    float len = length(n);
    if (w == 0.0 || !(len > 0.0)) return rgb;
    float nv = abs(dot(n, gToViewer)) / len;
    vec3 lit = (uLighting.x + uLighting.y * nv) * rgb + vec3(uLighting.z * pow(nv, uLighting.w));
    return mix(rgb, lit, w);
}
#endif

// The colour a sample of colour rgb and highlight h adds: tinted by the
// highlight under VF_HIGHLIGHT, then lit under VF_SHADING.
vec3 sampleColour(vec3 rgb, float h, vec3 original, vec3 xd, float s) {
#ifdef VF_HIGHLIGHT
    // Eq. 5.5: V = max(V - (1 - H) h, 0).
    rgb = max(rgb - (1.0 - uHighlightColour) * clamp(h, 0.0, 1.0), vec3(0.0));
#endif
#ifdef VF_SHADING
    rgb = shade(rgb, original, xd, s);
#endif
    return rgb;
}

// Front to back (eq. 2.3), one piece of opacity aSeg and colour rgb.
void composite(vec3 rgb, float aSeg, inout vec3 colour, inout float alpha) {
    colour += (1.0 - alpha) * aSeg * rgb;
    alpha += (1.0 - alpha) * aSeg;
}

// The ray in texture space, t = gO + gD * s with s in millimetres along
// it, and its sample grid: set once per fragment by rayInterval.
vec3 gO;
vec3 gD;
vec3 gInverseD;
float gSGrid;        // where the grid starts: full steps at gSGrid + k uStepMm
float gUnitLength;   // uStepMm / uGridUnits: segment ends lie on these units
float gSExit;
float gJitter;

// Interval: the ray of this pixel through the crop box, clipped to where
// anything can show (empty space skipping's visible box), with its start and
// end on the sample grid the whole ray would have, so that skipping cannot
// move a sample. False when nothing is in view. `nStart`: the grid unit of
// the first sample; `sStart`: its ray parameter.
bool rayInterval(out int nStart, out float sStart) {
    vec2 ndc = gl_FragCoord.xy / uViewport * 2.0 - 1.0;
    vec3 origin;
    vec3 direction;
    if (uPerspective) {
        origin = uEye;
        direction = normalize(uForward + uRight * ndc.x + uUp * ndc.y);
    } else {
        origin = uEye + uRight * ndc.x + uUp * ndc.y;
        direction = uForward;
    }
#ifdef VF_SHADING
    gToViewer = -normalize(direction);
#endif
    gO = (uLpsToTexture * vec4(origin, 1.0)).xyz;
    gD = mat3(uLpsToTexture) * direction;
    gInverseD = 1.0 / vec3(nonZero(gD.x), nonZero(gD.y), nonZero(gD.z));
    vec2 crop = boxSpan(gO, gInverseD, uCropMin, uCropMax);
    float sEnter = max(crop.x, 0.0);
    vec2 visible = boxSpan(gO, gInverseD, uVisibleMin, uVisibleMax);
    float vEnter = max(visible.x, sEnter);
    float vExit = min(visible.y, crop.y);
    nStart = 0;
    sStart = 0.0;
    if (!(crop.y > sEnter) || !(vExit > vEnter)) return false;
    // The sample grid starts a per-pixel fraction of a step before the
    // entry (the first segment is shorter), against wood-grain rings.
    gJitter = uJitter ? rayStartJitter() : 0.0;
    gSGrid = sEnter - gJitter * uStepMm;
    nStart = int(floor((vEnter - gSGrid) / uStepMm)) * uGridUnits;
    gUnitLength = uStepMm / float(uGridUnits);
    sStart = max(gSGrid + float(nStart) * gUnitLength, sEnter);
    gSExit = min(gSGrid + ceil((vExit - gSGrid) / uStepMm) * uStepMm, crop.y);
    return true;
}

#ifdef VF_LIMIT
// The benchmark's "limit": the same rays fetching only the volume.
vec4 limitColour(float sStart) {
    float sum = 0.0;
    for (int i = 0; i < 65536; ++i) {
        float s = sStart + (float(i) + 0.5) * uStepMm;
        if (s >= gSExit) break;
        countFetches(VF_FETCH_VOLUME, 1);
        sum += huAt(gO + gD * s);
    }
    return vec4(vec3(fract(sum * 1e-3)), 1.0);
}
#endif

// Leap: at the start of a full step whose original point p (voxels) is in
// an empty sub-block (MIP: a block that cannot outshine `brightest`), the
// grid unit where the ray lands past the empty cube around it; n when it
// cannot leap. Checked once per sub-block (MIP: block) the ray is in.
ivec3 gCheckedBlock = ivec3(-1);
vec3 gInverseLeapSpeed;
vec3 gInverseBlockVoxels;
vec3 gInverseSubBlockVoxels;

int leapLanding(vec3 p, float s, int n, float brightest) {
    ivec3 b = clamp(ivec3(p * gInverseBlockVoxels), ivec3(0), uBlocks - 1);
#ifdef VF_MIP
    ivec3 checking = b;
#else
    ivec3 checking = clamp(ivec3(p * gInverseSubBlockVoxels), ivec3(0), uSubBlocks - 1);
#endif
    if (checking == gCheckedBlock) return n;
    gCheckedBlock = checking;
    // The empty region: the cube of `size` blocks within dist - 1 of block
    // `corner`.
    vec3 corner = vec3(b);
    vec3 size = uBlockVoxels;
#ifdef VF_MIP
    // Trilinear samples stay within the block's range; the margin covers
    // the R16F fallback's rounding.
    countFetches(VF_FETCH_LEAP_GRID, 1);
    ivec2 block = texelFetch(uBlockMax, b, 0).rg;
    ivec3 blockVoxels = ivec3(uBlockVoxels);
    gInsideVoxelsMin = b * blockVoxels;
    gInsideVoxelsMax = block.g == 1 ? gInsideVoxelsMin + blockVoxels - 1 : ivec3(-1);
    float top = float(block.r);
    float dist = classify(top + 1.0 + abs(top) / 1024.0).r <= brightest ? 1.0 : 0.0;
#else
    countFetches(VF_FETCH_LEAP_GRID, 1);
    uint code = texelFetch(uEmptySpace, checking, 0).r;
    ivec3 subBlockVoxels = ivec3(uSubBlockVoxels);
    gInsideVoxelsMin = checking * subBlockVoxels;
    gInsideVoxelsMax = code == kInsideBody ? gInsideVoxelsMin + subBlockVoxels - 1 : ivec3(-1);
    float dist = code == kInsideBody ? -1.0 : float(code) - 1.0;
    if (dist == 0.0) {
        dist = 1.0;
        corner = vec3(checking);
        size = uSubBlockVoxels;
    }
#endif
    if (!(dist > 0.0)) return n;
    vec3 lo = (corner - (dist - 1.0)) * size;
    vec3 hi = (corner + dist) * size;
    float safe = uLeapGrid ? gridReach(lo, hi, gO + gD * s, gD) : speedReach(lo, hi, p, gD, gInverseLeapSpeed);
    safe = min(safe, gSExit - s + uStepMm);
    int nLand = int(floor((s + safe - gSGrid) * (1.0 / uStepMm) + kLeapMidpoint)) * uGridUnits;
#if !defined(VF_EFFECTS) && !defined(VF_EFFECTS_DIRECT)
    // The last step leapt over must have its sample, at its midpoint, within
    // reach; only the first step of a ray can be shorter than uStepMm.
    float sLand = gSGrid + float(nLand) * gUnitLength;
    if (0.5 * (max(sLand - uStepMm, s) + min(sLand, gSExit)) > s + safe) nLand -= uGridUnits;
#endif
    return max(nLand, n);
}

// Segment: the grid units per segment of a full step whose original chord
// is `chord` mm for `length` mm of ray. Where the mapping stretches the
// original (squeezed context) the step is cut into 2^ceil(log2 stretch)
// segments; coarseness = uGridUnits / units, kept in float (exact powers of
// two): llvmpipe has no vector integer division.
int segmentUnits(float chord, float length) {
    int units = uGridUnits;
#if defined(VF_EFFECTS) || defined(VF_EFFECTS_DIRECT)
    if (uAdaptiveStep) {
        float stretch = chord / max(length, 1e-6);
        float coarseness = 1.0;
        for (int k = 0; k < 8; ++k) {
            if (units > 1 && stretch > 1.01 * coarseness) {
                units >>= 1;
                coarseness *= 2.0;
            }
        }
    }
#endif
    return units;
}

// The colour and opacity of the original point x: classified, and nothing
// outside the body where the body mask is on.
vec4 classifiedSample(vec3 x) {
    countFetches(VF_FETCH_VOLUME, 1);
    vec4 c = classify(huAt(x));
#ifdef VF_MIP
    bool shows = c.r > 0.0;
#else
    // Without opacity a sample adds nothing (eq. 2.3), whatever its colour.
    bool shows = c.a > 0.0;
#endif
    if (uBodyMask && shows && outsideBody(x)) c = vec4(0.0);
    return c;
}

void main() {
    gColourLutMap = lutCoordinateMap(uColourLutSize);
    gEffectLutMap = lutCoordinateMap(uEffectLutSize);
    gEffectInverseSize = 1.0 / uEffectSize;
#ifdef VF_SHADING
    gTextureToLpsT = transpose(mat3(uLpsToTexture));
#endif
    int nStart;
    float sStart;
    if (!rayInterval(nStart, sStart)) {
        fragColour = vec4(0.0);
        return;
    }
#ifdef VF_LIMIT
    fragColour = limitColour(sStart);
#else
    vec3 colour = vec3(0.0);
    float alpha = 0.0;
    float brightest = 0.0;
    // Segment ends on integer multiples of gUnitLength from gSGrid, as in
    // the reference renderer, so equal steps give equal samples. The entry
    // lies in grid unit floor(jitter * units) (exact: a 24-bit fraction).
    int units = uGridUnits;
    int n = nStart > 0 ? nStart : int(floor(gJitter * float(units)));
    float s = sStart;
#if defined(VF_EFFECTS) || defined(VF_EFFECTS_DIRECT)
    gMappingSpan = boxSpan(gO, gInverseD, uMappingMin, uMappingMax);
    gHighlightSpan = boxSpan(gO, gInverseD, uHighlightMin, uHighlightMax);
    gUnattenuatedSpan = boxSpan(gO, gInverseD, uUnattenuatedMin, uUnattenuatedMax);
#endif
    Effect e0 = effectAt(gO + gD * s, s);
    Effect e1 = e0;
    // The current full step ends at grid unit nFull; n >= nFull starts one.
    int nFull = n;
    float sFull = s;
    gInverseLeapSpeed = 1.0 / max((uLeapSpeed * abs(gD)) * uVoxels, 1e-9);
    gInverseBlockVoxels = 1.0 / uBlockVoxels;
    gInverseSubBlockVoxels = 1.0 / uSubBlockVoxels;
    float inverseOpacityUnit = 1.0 / uOpacityUnitMm;
    float inversePieces = 1.0 / float(uRefinePieces);
    int n1 = n;
    float sEnd = s;
    float len = 0.0;
    // A segment that turns out opaque enough is resampled in uRefinePieces
    // pieces along its original chord, so that surfaces are found to a
    // fraction of the step. The pieces are iterations of this loop, not an
    // inner loop: every iteration takes one sample, so SIMD lanes that do not
    // refine do not run a masked inner loop (on llvmpipe that loop cost as
    // much as all the rest). piece >= 0: this iteration takes that piece of
    // the segment [s, sEnd]; -1: it starts the next segment.
    int piece = -1;
    // With an odd count the middle piece is centred where the segment was
    // sampled: that sample is kept and composited after the piece before it,
    // so refining costs uRefinePieces - 1 iterations.
    int midPiece = (uRefinePieces & 1) == 1 ? uRefinePieces / 2 : -1;
    vec3 midColour = vec3(0.0);
    float midOpacity = 0.0;
#ifdef VF_COUNT_SAMPLES
    int samples = 0;
#endif
    // An iteration that is not refining reads the effects at one point, sq,
    // from one call site: llvmpipe runs every branch that any of its SIMD
    // lanes takes, so lanes wanting the effects at points of different roles
    // still cost one evaluation. The roles: 0 the end of a segment, 1 the end
    // of a full step (its level; the step is sampled at once when it is one
    // segment), 2 where a leap lands.
    for (int i = 0; i < 65536 * 17; ++i) {
        bool refining = piece >= 0;
        if (!refining) {
            float sq = s;
            int role = 0;
            if (s >= gSExit) break;
            if (n >= nFull) {
                role = 1;
                int nLand = uLeap ? leapLanding(e0.original * uVoxels, s, n, brightest) : n;
                if (nLand > n) {
                    role = 2;
                    n = nLand;
                    s = min(gSGrid + float(n) * gUnitLength, gSExit);
                    sq = s;
                } else {
                    nFull = (n & ~(uGridUnits - 1)) + uGridUnits;
                    sFull = min(gSGrid + float(nFull) * gUnitLength, gSExit);
                    sq = sFull;
                }
            } else {
                // (n / units + 1) * units with units a power of two and n >= 0.
                n1 = min((n & ~(units - 1)) + units, nFull);
                sEnd = min(gSGrid + float(n1) * gUnitLength, gSExit);
                sq = sEnd;
            }
            Effect eq = effectAt(gO + gD * sq, sq);
            if (role == 2) {
                e0 = eq;
                continue;
            }
#if defined(VF_EFFECTS) || defined(VF_EFFECTS_DIRECT)
            // The original chord from e0 to eq: of the full step (role 1),
            // which sets its level, or of the segment.
            float chord = length(uTextureToMm * (eq.original - e0.original));
#endif
            if (role == 1) {
#if defined(VF_EFFECTS) || defined(VF_EFFECTS_DIRECT)
                units = segmentUnits(chord, sFull - s);
#endif
                n1 = min((n & ~(units - 1)) + units, nFull);
                // Cut into segments: the next iteration reads the first end.
                if (n1 != nFull) continue;
                sEnd = sFull;
            }
            e1 = eq;
#if defined(VF_EFFECTS) || defined(VF_EFFECTS_DIRECT)
            len = chord;
#else
            // Without a mapping the original chord is the ray's own.
            len = sEnd - s;
#endif
        }
        float t = refining ? (float(piece) + 0.5) * inversePieces : 0.5;
        vec3 x = refining ? mix(e0.original, e1.original, t) : 0.5 * (e0.original + e1.original);
        float att = refining ? mix(e0.attenuation, e1.attenuation, t) : 0.5 * (e0.attenuation + e1.attenuation);
        vec4 c = classifiedSample(x);
#ifdef VF_COUNT_SAMPLES
        ++samples;
#endif
#ifdef VF_MIP
        brightest = max(brightest, c.r * att);
#else
        // Opacity correction by the length (of the segment or the piece) in
        // the original volume.
        float exponent = len * inverseOpacityUnit * (refining ? inversePieces : 1.0);
        float transmittance = log2(max(1.0 - c.a * att, 1e-30));
        float aSeg = 1.0 - exp2(exponent * transmittance);
        float h = refining ? mix(e0.highlight, e1.highlight, t) : 0.5 * (e0.highlight + e1.highlight);
        float sAt = mix(s, sEnd, t);
        vec3 rgb = aSeg > 0.0 ? sampleColour(c.rgb, h, x, gO + gD * sAt, sAt) : vec3(0.0);
        if (!refining && uRefinePieces > 1 && aSeg > uRefineOpacity) {
            midColour = rgb;
            midOpacity = 1.0 - exp2(exponent * inversePieces * transmittance);
            piece = 0;
            continue;
        }
        composite(rgb, aSeg, colour, alpha);
        if (refining) {
            bool midNext = piece + 1 == midPiece;
            float midA = midNext && alpha < uEarlyTermination ? midOpacity : 0.0;
            composite(midColour, midA, colour, alpha);
            piece += midNext ? 2 : 1;
        }
        if (alpha >= uEarlyTermination) break;
        if (refining) {
            if (piece < uRefinePieces) continue;
            piece = -1;
        }
#endif
        e0 = e1;
        s = sEnd;
        n = n1;
    }
#ifdef VF_MIP
    fragColour = vec4(vec3(brightest), 1.0);
#else
    fragColour = vec4(colour, alpha);
#endif
#ifdef VF_COUNT_SAMPLES
    fragColour = vec4(vec3(ivec3(samples, samples >> 8, samples >> 16) & 255) / 255.0, 1.0);
#endif
#endif
#ifdef VF_COUNT_FETCHES
    fragColour = vec4(vec3(ivec3(gFetches, gFetches >> 8, gFetches >> 16) & 255) / 255.0, 1.0);
#endif
}
