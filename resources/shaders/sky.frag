#version 330 core
// Sky gradient from the horizon to the zenith, a warm glow and disc around the sun, and a haze
// below the horizon that matches the ground's fog. No pow(): llvmpipe pays dearly for it on
// every pixel of the screen.
in vec3 vDirection;
uniform vec3 uZenith;
uniform vec3 uHorizon;
uniform vec3 uSunDirection;
out vec4 outColour;
void main() {
  vec3 direction = normalize(vDirection);
  float up = direction.y;
  vec3 colour = mix(uHorizon, uZenith, sqrt(clamp(up, 0.0, 1.0)));
  colour = mix(colour, uHorizon * 0.92, clamp(-up * 6.0, 0.0, 1.0));
  float sun = max(dot(direction, uSunDirection), 0.0);
  float s2 = sun * sun, s4 = s2 * s2, s8 = s4 * s4;
  colour += vec3(1.0, 0.85, 0.6) * (0.22 * s8 * s4 + 0.9 * smoothstep(0.9994, 0.9997, sun));
  outColour = vec4(colour, 1.0);
}
