#version 330 core
// The viewer's ground: a flat grid, so the light is one colour for all of it and the fog is
// computed per vertex (the grid is fine enough for it); the fragment shader only samples.
layout(location = 0) in vec3 inPosition;
uniform mat4 uViewProjection;
uniform vec3 uEye;
uniform float uGroundTile;  // metres per texture repeat
out vec2 vUv;
out float vFog;
void main() {
  vUv = inPosition.xz / uGroundTile;
  float distance = length(inPosition - uEye);
  vFog = clamp(1.0 - exp(-distance * distance * (1.0 / 4900.0)), 0.0, 1.0);
  gl_Position = uViewProjection * vec4(inPosition, 1.0);
}
