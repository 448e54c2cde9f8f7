#version 300 es
// View marker lines (the focus region outline, the slice axes) given in pixels with
// (0, 0) at the top-left corner, as core's projectToScreen returns them.
precision highp float;

uniform vec2 uViewport;
in vec2 aPosition;
in vec4 aColour;
out vec4 vColour;

void main() {
    vec2 ndc = aPosition / uViewport * 2.0 - 1.0;
    gl_Position = vec4(ndc.x, -ndc.y, 0.0, 1.0);
    vColour = aColour;
}
