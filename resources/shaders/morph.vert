#version 330 core
// A part's transition draw data (product.md §2.3, §2.4): world-space positions, UVs in both
// drawings (pixels) and the margin coordinate m.
layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec2 inUvSource;
layout(location = 2) in vec2 inUvTarget;
layout(location = 3) in float inCut;
uniform mat4 uViewProjection;
uniform vec2 uSourceSize;  // drawing sizes in pixels, to normalise the UVs
uniform vec2 uTargetSize;
out vec2 vUvSource;
out vec2 vUvTarget;
out float vCut;
void main() {
  vUvSource = inUvSource / uSourceSize;
  vUvTarget = inUvTarget / uTargetSize;
  vCut = inCut;
  gl_Position = uViewProjection * vec4(inPosition, 1.0);
}
