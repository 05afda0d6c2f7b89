#version 330 core
// Glyph coverage from a one-channel atlas times the vertex colour (straight alpha).
in vec2 vUv;
in vec4 vColour;
uniform sampler2D uGlyphs;
out vec4 outColour;
void main() {
  float coverage = texture(uGlyphs, vUv).r;
  if (coverage * vColour.a <= 0.0) discard;
  outColour = vec4(vColour.rgb, vColour.a * coverage);
}
