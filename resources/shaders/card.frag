#version 330 core
// Straight-alpha drawing, blended with SRC_ALPHA / ONE_MINUS_SRC_ALPHA.
in vec2 vUv;
uniform sampler2D uDrawing;
uniform float uOpacity;
out vec4 outColour;
void main() {
  vec4 texel = texture(uDrawing, vUv);
  if (texel.a <= 0.0) discard;
  outColour = vec4(texel.rgb, texel.a * uOpacity);
}
