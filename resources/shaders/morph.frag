#version 330 core
// Cross-dissolve of the two drawings riding on the morph, the per-fragment margin cut, and
// premultiplied output (blend ONE, ONE_MINUS_SRC_ALPHA), as the CPU rasterizer does.
in vec2 vUvSource;
in vec2 vUvTarget;
in float vCut;
uniform sampler2D uSource;
uniform sampler2D uTarget;
uniform int uMode;  // 0 morph (both, blended), 1 source only, 2 target only, 3 heat map of k (in vCut)
uniform float uBlend;
uniform float uOpacity;
uniform float uCutThreshold;
out vec4 outColour;
vec4 premultiplied(vec4 texel) { return vec4(texel.rgb * texel.a, texel.a); }
// k = 0 green, 0.25 yellow, >= 0.5 red; a flipped triangle (k huge) magenta.
vec3 heat(float k) {
  if (k > 1e8) return vec3(1.0, 0.0, 1.0);
  float s = clamp(k / 0.5, 0.0, 1.0);
  return s < 0.5 ? mix(vec3(0.1, 0.8, 0.2), vec3(1.0, 0.9, 0.1), s * 2.0) : mix(vec3(1.0, 0.9, 0.1), vec3(0.9, 0.1, 0.1), s * 2.0 - 1.0);
}
void main() {
  if (uMode == 3) {
    outColour = vec4(heat(vCut), 1.0) * uOpacity;
    return;
  }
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
