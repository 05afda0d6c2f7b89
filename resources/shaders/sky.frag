#version 330 core
// Sky gradient from the horizon to the zenith, a warm glow and disc around the sun, and a haze
// below the horizon that matches the ground's fog.
in vec2 vNdc;
uniform mat4 uInverseViewProjection;  // of the view without its translation
uniform vec3 uZenith;
uniform vec3 uHorizon;
uniform vec3 uSunDirection;
out vec4 outColour;
void main() {
  vec4 far = uInverseViewProjection * vec4(vNdc, 1.0, 1.0);
  vec3 direction = normalize(far.xyz / far.w);
  float up = direction.y;
  vec3 colour = mix(uHorizon, uZenith, pow(clamp(up, 0.0, 1.0), 0.55));
  colour = mix(colour, uHorizon * 0.92, clamp(-up * 6.0, 0.0, 1.0));
  float sun = max(dot(direction, uSunDirection), 0.0);
  colour += vec3(1.0, 0.85, 0.6) * (0.22 * pow(sun, 12.0) + 0.9 * smoothstep(0.9994, 0.9997, sun));
  outColour = vec4(colour, 1.0);
}
