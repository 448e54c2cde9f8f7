#version 300 es
// A flat colour, or a texture (text rendered by SDL_ttf, pane images)
// tinted by it; premultiplied output for GL_ONE, GL_ONE_MINUS_SRC_ALPHA.
precision highp float;

uniform vec4 uColour;
uniform sampler2D uTexture;
uniform int uTextured;
in vec2 vTexCoord;
out vec4 fragColour;

void main() {
    vec4 c = uColour;
    if (uTextured == 1) c *= texture(uTexture, vTexCoord);
    fragColour = vec4(c.rgb * c.a, c.a);
}
