#version 330 core
// Overlay text and panels: pixel positions (y down from the top-left), glyph-atlas UVs, colour.
layout(location = 0) in vec2 inPixel;
layout(location = 1) in vec2 inUv;
layout(location = 2) in vec4 inColour;
uniform vec2 uScreen;
out vec2 vUv;
out vec4 vColour;
void main() {
  vUv = inUv;
  vColour = inColour;
  gl_Position = vec4(inPixel.x / uScreen.x * 2.0 - 1.0, 1.0 - inPixel.y / uScreen.y * 2.0, 0.0, 1.0);
}
