#version 300 es
// A flat colour, or a texture (text rendered by SDL_ttf, pane images)
// tinted by it; premultiplied output for GL_ONE, GL_ONE_MINUS_SRC_ALPHA.
precision highp float;

uniform sampler2D uTexture;
in vec3 vTexCoord;
in vec4 vColour;
out vec4 fragColour;

void main() {
    // Sampled in uniform control flow; flat quads share the batch's
    // texture unit and ignore what it holds.
    vec4 t = texture(uTexture, vTexCoord.xy);
    vec4 c = vTexCoord.z > 0.5 ? vColour * t : vColour;
    fragColour = vec4(c.rgb * c.a, c.a);
}
