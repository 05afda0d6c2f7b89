#version 330 core
// Billboard-plane geometry: positions are already in world space.
layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec2 inUv;
uniform mat4 uViewProjection;
out vec2 vUv;
void main() {
  vUv = inUv;
  gl_Position = uViewProjection * vec4(inPosition, 1.0);
}
