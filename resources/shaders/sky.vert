#version 330 core
// A full-screen triangle; each corner carries its view direction (the far plane through the
// inverse view-projection without translation), interpolated for the fragment shader.
uniform mat4 uInverseViewProjection;
out vec3 vDirection;
void main() {
  vec2 corner = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  vec4 far = uInverseViewProjection * vec4(corner, 1.0, 1.0);
  vDirection = far.xyz / far.w;
  gl_Position = vec4(corner, 1.0, 1.0);
}
