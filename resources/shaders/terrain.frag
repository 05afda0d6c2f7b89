#version 330 core
// Meadow texture times the light (sun on a horizontal surface plus sky ambient, with the tint
// folded in), then the fog toward the horizon colour.
in vec2 vUv;
in float vFog;
uniform sampler2D uGroundTexture;
uniform vec3 uLitTint;
uniform vec3 uFogColour;
out vec4 outColour;
void main() {
  vec3 colour = texture(uGroundTexture, vUv).rgb * uLitTint;
  outColour = vec4(mix(colour, uFogColour, vFog), 1.0);
}
