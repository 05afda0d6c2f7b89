#version 330 core
// Props and the ground: world position and normal for the lighting in lit.frag.
layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
uniform mat4 uModel;
uniform mat4 uViewProjection;
out vec3 vWorld;
out vec3 vNormal;
out vec3 vLocal;
void main() {
  vec4 world = uModel * vec4(inPosition, 1.0);
  vWorld = world.xyz;
  vLocal = inPosition;
  vNormal = mat3(uModel) * inNormal;  // models are rotations and axis scales: fine after normalize
  gl_Position = uViewProjection * world;
}
