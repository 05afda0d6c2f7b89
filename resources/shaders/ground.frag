#version 330 core
// Ground plane with a one-metre grid that fades with distance.
in vec3 vWorld;
uniform vec3 uBase;
uniform vec3 uLine;
out vec4 outColour;
void main() {
  vec2 cell = abs(fract(vWorld.xz + 0.5) - 0.5) / fwidth(vWorld.xz);
  float line = 1.0 - clamp(min(cell.x, cell.y), 0.0, 1.0);
  float fade = clamp(1.0 - length(vWorld.xz) / 12.0, 0.0, 1.0);
  outColour = vec4(mix(uBase, uLine, line * fade), 1.0);
}
