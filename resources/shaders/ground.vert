#version 330 core
layout(location = 0) in vec3 inPosition;
uniform mat4 uViewProjection;
out vec3 vWorld;
void main() {
  vWorld = inPosition;
  gl_Position = uViewProjection * vec4(inPosition, 1.0);
}
