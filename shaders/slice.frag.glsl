#version 300 es
// A slice (MPR) view: each fragment is a point of the slice plane in patient
// millimetres, taken to texture space, moved by the mapping of the effect
// LUTs (6.8, the same texels as the 3D view) and shown through the colour
// ramp as a window. Points outside the volume are black.
//
// Variants: VF_EFFECTS, VF_VOLUME_HALF as in raycast.frag.glsl;
// VF_COLOUR_MAP blends the window's grey toward the colour map
// (core/ReferenceRenderer.h, SliceRenderParams::colourMap).
#include "volume-sampling.glsl"

uniform sampler2D uColourLut;

uniform vec2 uViewport;
uniform vec3 uCentre;     // patient point at the image centre
uniform vec3 uRight;      // mm per pixel toward screen right
uniform vec3 uUp;         // mm per pixel toward screen top
uniform mat4 uLpsToTexture;
uniform vec2 uHuToLut;
uniform float uColourLutSize;
uniform float uEffectLutSize;
uniform vec3 uEffectMin;   // the effects' domain (raycast.frag.glsl)
uniform vec3 uEffectSize;
uniform vec3 uHighlightColour;
#ifdef VF_COLOUR_MAP
uniform sampler2D uColourMap;  // N x 1 RGBA over the colour LUT's value range
uniform float uColourMapSize;
#endif

out vec4 fragColour;

float lutCoordinate(float x, float n) {
    return (x * (n - 1.0) + 0.5) / n;
}

void main() {
    vec2 fromCentre = gl_FragCoord.xy - 0.5 * uViewport;
    vec3 p = uCentre + uRight * fromCentre.x + uUp * fromCentre.y;
    vec3 x = (uLpsToTexture * vec4(p, 1.0)).xyz;
    if (any(lessThan(x, vec3(0.0))) || any(greaterThan(x, vec3(1.0)))) {
        fragColour = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    vec3 original = x;
    float amount = 0.0;
#ifdef VF_EFFECTS
    // Outside the effects' domain (the crop box) the effects are the identity.
    vec3 xd = (x - uEffectMin) / uEffectSize;
    if (all(greaterThanEqual(xd, vec3(0.0))) && all(lessThanEqual(xd, vec3(1.0)))) {
        vec4 ex, ey, ez;
        effectTexels(vec3(lutCoordinate(xd.x, uEffectLutSize), lutCoordinate(xd.y, uEffectLutSize),
                          lutCoordinate(xd.z, uEffectLutSize)),
                     ex, ey, ez);
        vec3 disp = vec3(ex.r * ey.g * ez.g, ey.r * ex.g * ez.g, ez.r * ex.g * ey.g);
        original = clamp(x - disp * uEffectSize, uEffectMin, uEffectMin + uEffectSize);
        amount = clamp(ex.a * ey.a * ez.a, 0.0, 1.0);
    }
#endif
    float u = clamp(huAt(original) * uHuToLut.x + uHuToLut.y, 0.0, 1.0);
    vec3 colour = vec3(texture(uColourLut, vec2(lutCoordinate(u, uColourLutSize), 0.5)).r);
#ifdef VF_COLOUR_MAP
    vec4 mapped = texture(uColourMap, vec2(lutCoordinate(u, uColourMapSize), 0.5));
    colour = mix(colour, mapped.rgb, mapped.a);
#endif
    // Eq. 5.5.
    fragColour = vec4(max(colour - (1.0 - uHighlightColour) * amount, vec3(0.0)), 1.0);
}
