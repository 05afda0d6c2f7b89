#version 330 core
// Darkens the ground under something standing on it (blend ZERO, ONE_MINUS_SRC_ALPHA).
in vec2 vCorner;
uniform float uStrength;
out vec4 outColour;
void main() {
  float r = length(vCorner);
  float a = uStrength * (1.0 - smoothstep(0.25, 1.0, r));
  if (a <= 0.0) discard;
  outColour = vec4(0.0, 0.0, 0.0, a);
}
