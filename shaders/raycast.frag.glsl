#version 300 es
// The volume ray caster: one ray per fragment, front to back with early ray
// termination (eq. 2.3), or MIP (2.6.3), with the focus+context effects
// read per sample from the three effect LUTs (6.8). The image model is the
// one of src/core/ReferenceRenderer.h, which renders the same in double.
//
// Variants (#defines): VF_EFFECTS reads the effect LUTs, VF_MIP makes a MIP,
// VF_VOLUME_HALF reads the R16F fallback volume, VF_LIMIT only
// fetches the volume along the same rays (the benchmark's "limit" row).
//
// Everything that addresses a texture or accumulates is highp: mediump is
// fp16 on embedded GPUs, 1/1024 of a 512-voxel axis is half a voxel.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp sampler3D;

uniform sampler3D uVolume;
uniform sampler2D uColourLut;   // N x 1 RGBA: grey of the colour ramp, opacity
uniform sampler2D uEffectX;     // N x 1 RGBA: offset, mask, attenuation, highlight
uniform sampler2D uEffectY;
uniform sampler2D uEffectZ;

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
uniform float uRefineOpacity;   // segments more opaque than this are refined; > 1: never
uniform int uRefinePieces;      // 1 to 16         // kAdaptiveSubdivision: segment ends lie on step / uGridUnits
uniform vec2 uHuToLut;          // lut coordinate = hu * x + y
uniform float uColourLutSize;
uniform float uEffectLutSize;
uniform vec4 uEffectScale[3];   // range scaling of 8-bit LUTs; 1 and 0 otherwise
uniform vec4 uEffectBias[3];
uniform vec3 uHighlightColour;

out vec4 fragColour;

// Texel i of an N-texel LUT holds x = i / (N - 1): x = 0 and 1 sit on the
// first and last texel centres (core/EffectLut.h, lutTextureCoordinate).
float lutCoordinate(float x, float n) {
    return (x * (n - 1.0) + 0.5) / n;
}

float huAt(vec3 t) {
#ifdef VF_VOLUME_HALF
    return texture(uVolume, t).r;  // R16F holds HU itself
#else
    return texture(uVolume, t).r * 32767.0;
#endif
}

struct Effect {
    vec3 original;
    float attenuation;
    float highlight;
};

Effect effectAt(vec3 x) {
#ifdef VF_EFFECTS
    // 6.8 steps 1-6.
    vec4 ex = texture(uEffectX, vec2(lutCoordinate(x.x, uEffectLutSize), 0.5)) * uEffectScale[0] + uEffectBias[0];
    vec4 ey = texture(uEffectY, vec2(lutCoordinate(x.y, uEffectLutSize), 0.5)) * uEffectScale[1] + uEffectBias[1];
    vec4 ez = texture(uEffectZ, vec2(lutCoordinate(x.z, uEffectLutSize), 0.5)) * uEffectScale[2] + uEffectBias[2];
    vec3 disp = vec3(ex.r * ey.g * ez.g, ey.r * ex.g * ez.g, ez.r * ex.g * ey.g);
    vec2 attenuationHighlight = ex.ba * ey.ba * ez.ba;
    return Effect(clamp(x - disp, 0.0, 1.0), attenuationHighlight.x, attenuationHighlight.y);
#else
    return Effect(x, 1.0, 0.0);
#endif
}

vec4 classify(float hu) {
    float u = clamp(hu * uHuToLut.x + uHuToLut.y, 0.0, 1.0);
    return texture(uColourLut, vec2(lutCoordinate(u, uColourLutSize), 0.5));
}

float nonZero(float v) {
    return abs(v) < 1e-12 ? 1e-12 : v;
}

void main() {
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
    // In texture space t = o + d * s, s in millimetres along the ray.
    vec3 o = (uLpsToTexture * vec4(origin, 1.0)).xyz;
    vec3 d = mat3(uLpsToTexture) * direction;
    vec3 inverse = 1.0 / vec3(nonZero(d.x), nonZero(d.y), nonZero(d.z));
    vec3 s0 = (uCropMin - o) * inverse;
    vec3 s1 = (uCropMax - o) * inverse;
    vec3 sNear = min(s0, s1);
    vec3 sFar = max(s0, s1);
    float sEnter = max(max(sNear.x, sNear.y), max(sNear.z, 0.0));
    float sExit = min(min(sFar.x, sFar.y), sFar.z);
    // Empty space skipping: start and end on the sample grid the whole ray
    // would have, so that skipping cannot move a sample.
    vec3 v0 = (uVisibleMin - o) * inverse;
    vec3 v1 = (uVisibleMax - o) * inverse;
    vec3 vNear = min(v0, v1);
    vec3 vFar = max(v0, v1);
    float vEnter = max(max(vNear.x, vNear.y), max(vNear.z, sEnter));
    float vExit = min(min(vFar.x, vFar.y), min(vFar.z, sExit));
    if (!(sExit > sEnter) || !(vExit > vEnter)) {
        fragColour = vec4(0.0);
        return;
    }
    int nStart = int(floor((vEnter - sEnter) / uStepMm)) * uGridUnits;
    float unitLength = uStepMm / float(uGridUnits);
    float sStart = sEnter + float(nStart) * unitLength;
    sExit = min(sEnter + ceil((vExit - sEnter) / uStepMm) * uStepMm, sExit);

#ifdef VF_LIMIT
    float sum = 0.0;
    for (int i = 0; i < 65536; ++i) {
        float s = sStart + (float(i) + 0.5) * uStepMm;
        if (s >= sExit) break;
        sum += huAt(o + d * s);
    }
    fragColour = vec4(vec3(fract(sum * 1e-3)), 1.0);
#else
    vec3 colour = vec3(0.0);
    float alpha = 0.0;
    float brightest = 0.0;
    // Segment ends on integer multiples of unitLength from the entry, as in
    // the reference renderer, so equal steps give equal samples.
    int n = nStart;
    int units = uGridUnits;
    float s = sStart;
    Effect e0 = effectAt(o + d * s);
    for (int i = 0; i < 65536; ++i) {
        if (s >= sExit) break;
        int n1 = (n / units + 1) * units;
        float s1 = min(sEnter + float(n1) * unitLength, sExit);
        float hd = s1 - s;
        Effect e1 = effectAt(o + d * s1);
        float len = length(uTextureToMm * (e1.original - e0.original));
        float hu = huAt(0.5 * (e0.original + e1.original));
        float att = 0.5 * (e0.attenuation + e1.attenuation);
        vec4 c = classify(hu);
#ifdef VF_MIP
        brightest = max(brightest, c.r * att);
#else
        // Opacity correction by the segment's length in the original volume.
        // A segment that turns out opaque enough is resampled in uRefinePieces
        // pieces along its original chord, so that surfaces are found to a
        // fraction of the step (pieces == 1 is the segment's own sample).
        float aMid = 1.0 - exp2(len / uOpacityUnitMm * log2(max(1.0 - c.a * att, 1e-30)));
        int pieces = aMid > uRefineOpacity ? uRefinePieces : 1;
        for (int j = 0; j < 16; ++j) {
            if (j >= pieces || alpha >= uEarlyTermination) break;
            float t = (float(j) + 0.5) / float(pieces);
            vec4 cj = pieces == 1 ? c : classify(huAt(mix(e0.original, e1.original, t)));
            float a = cj.a * mix(e0.attenuation, e1.attenuation, t);
            float aSeg = 1.0 - exp2(len / (float(pieces) * uOpacityUnitMm) * log2(max(1.0 - a, 1e-30)));
#ifdef VF_EFFECTS
            // Eq. 5.5: V = max(V - (1 - H) h, 0).
            vec3 rgb = max(cj.rgb - (1.0 - uHighlightColour) * clamp(mix(e0.highlight, e1.highlight, t), 0.0, 1.0),
                           vec3(0.0));
#else
            vec3 rgb = cj.rgb;
#endif
            colour += (1.0 - alpha) * aSeg * rgb;
            alpha += (1.0 - alpha) * aSeg;
        }
        if (alpha >= uEarlyTermination) break;
#endif
        if (uAdaptiveStep) {
            // Squeezed context (stretch > 1) gets step / 2^ceil(log2 stretch).
            float stretch = len / max(hd, 1e-6);
            units = uGridUnits;
            for (int k = 0; k < 8; ++k) {
                if (units > 1 && stretch > 1.01 * float(uGridUnits / units)) units /= 2;
            }
        }
        e0 = e1;
        s = s1;
        n = n1;
    }
#ifdef VF_MIP
    fragColour = vec4(vec3(brightest), 1.0);
#else
    fragColour = vec4(colour, alpha);
#endif
#endif
}
