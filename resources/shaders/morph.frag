#version 330 core
// Cross-dissolve of the two drawings riding on the morph, the per-fragment margin cut, and
// premultiplied output (blend ONE, ONE_MINUS_SRC_ALPHA), as the CPU rasterizer does.
in vec2 vUvSource;
in vec2 vUvTarget;
in float vCut;
uniform sampler2D uSource;
uniform sampler2D uTarget;
uniform int uMode;  // 0 morph (both, blended), 1 source only, 2 target only
uniform float uBlend;
uniform float uOpacity;
uniform float uCutThreshold;
out vec4 outColour;
vec4 premultiplied(vec4 texel) { return vec4(texel.rgb * texel.a, texel.a); }
void main() {
  if (vCut > uCutThreshold) discard;
  vec4 colour;
  if (uMode == 1) {
    colour = premultiplied(texture(uSource, vUvSource));
  } else if (uMode == 2) {
    colour = premultiplied(texture(uTarget, vUvTarget));
  } else {
    colour = mix(premultiplied(texture(uSource, vUvSource)), premultiplied(texture(uTarget, vUvTarget)), uBlend);
  }
  colour *= uOpacity;
  if (colour.a <= 0.0) discard;
  outColour = colour;
}
