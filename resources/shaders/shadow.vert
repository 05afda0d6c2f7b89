#version 330 core
// A soft shadow on the ground: a quad in world space, its corners at (-1..1, -1..1).
layout(location = 0) in vec2 inCorner;
uniform mat4 uViewProjection;
uniform vec3 uCentre;
uniform vec2 uAxisX;  // ground-plane half axes of the ellipse
uniform vec2 uAxisZ;
out vec2 vCorner;
void main() {
  vCorner = inCorner;
  vec2 p = uCentre.xz + uAxisX * inCorner.x + uAxisZ * inCorner.y;
  gl_Position = uViewProjection * vec4(p.x, uCentre.y, p.y, 1.0);
}
