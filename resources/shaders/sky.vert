#version 330 core
// A full-screen triangle; the fragment shader turns each pixel into a view direction.
out vec2 vNdc;
void main() {
  vec2 corner = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  vNdc = corner;
  gl_Position = vec4(corner, 1.0, 1.0);
}
