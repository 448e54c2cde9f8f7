// What the ray caster and the slice views read alike: the volume's HU and
// the three effect LUTs (6.8). Each of them says #include "volume-sampling.glsl"
// after its #version line and comments; render/ShaderSources.h puts this
// text there (GLSL ES has no #include). No #version: it is no shader itself.
//
// Textures are read with textureLod at level 0: none has mipmaps, and
// llvmpipe then skips the derivatives that texture() computes per fetch
// (5 % of the plain renderer's time).
//
// Everything that addresses a texture or accumulates is highp: mediump is
// fp16 on embedded GPUs, 1/1024 of a 512-voxel axis is half a voxel.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp sampler3D;

uniform sampler3D uVolume;
uniform sampler2D uEffectX;     // N x 1 RGBA: offset, mask, attenuation, highlight
uniform sampler2D uEffectY;
uniform sampler2D uEffectZ;
uniform vec4 uEffectScale[3];   // range scaling of 8-bit LUTs; 1 and 0 otherwise
uniform vec4 uEffectBias[3];

// VF_VOLUME_HALF: the R16F fallback volume, which holds HU itself.
float huAt(vec3 t) {
#ifdef VF_VOLUME_HALF
    return textureLod(uVolume, t, 0.0).r;
#else
    return textureLod(uVolume, t, 0.0).r * 32767.0;
#endif
}

// The effect LUTs' texels at LUT coordinates u, one LUT per axis.
void effectTexels(vec3 u, out vec4 ex, out vec4 ey, out vec4 ez) {
    ex = textureLod(uEffectX, vec2(u.x, 0.5), 0.0) * uEffectScale[0] + uEffectBias[0];
    ey = textureLod(uEffectY, vec2(u.y, 0.5), 0.0) * uEffectScale[1] + uEffectBias[1];
    ez = textureLod(uEffectZ, vec2(u.z, 0.5), 0.0) * uEffectScale[2] + uEffectBias[2];
}
