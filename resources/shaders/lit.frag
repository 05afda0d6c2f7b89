#version 330 core
// Sun (Lambert) plus hemisphere ambient, a contact darkening near the ground, surface detail per
// material, and distance fog toward the horizon colour.
in vec3 vWorld;
in vec3 vNormal;
in vec3 vLocal;
uniform vec3 uColour;
uniform int uMaterial;  // 0 plain, 1 ground (texture), 2 wooden crate, 3 stone, 4 bark, 5 foliage
uniform sampler2D uGroundTexture;
uniform float uGroundTile;  // metres per texture repeat
uniform vec3 uSunDirection;
uniform vec3 uSunColour;
uniform vec3 uSkyAmbient;
uniform vec3 uGroundAmbient;
uniform vec3 uFogColour;
uniform vec3 uEye;
out vec4 outColour;

float hash(vec3 p) { return fract(sin(dot(p, vec3(12.9898, 78.233, 37.719))) * 43758.5453); }

void main() {
  vec3 n = normalize(vNormal);
  vec3 albedo = uColour;
  if (uMaterial == 1) {
    albedo = uColour * texture(uGroundTexture, vWorld.xz / uGroundTile).rgb * 2.0;
  } else if (uMaterial == 2) {
    // Planks along the box's local y, a darker frame at the edges of each face.
    vec3 q = abs(vLocal);
    float edge = max(max(min(q.x, q.y) , min(q.y, q.z)), min(q.x, q.z));
    float frame = smoothstep(0.40, 0.43, edge);
    float plank = smoothstep(0.46, 0.5, abs(fract(vLocal.y * 4.0 + 0.5) - 0.5) * 2.0);
    albedo *= (1.0 - 0.25 * frame) * (1.0 - 0.18 * plank) * (0.92 + 0.08 * hash(floor(vLocal * 8.0)));
  } else if (uMaterial == 3) {
    float course = smoothstep(0.46, 0.5, abs(fract(vWorld.y * 2.5) - 0.5));
    albedo *= (1.0 - 0.15 * course) * (0.94 + 0.06 * hash(floor(vWorld * 6.0)));
  } else if (uMaterial == 4) {
    albedo *= 0.85 + 0.15 * sin(atan(vLocal.x, vLocal.z) * 14.0 + vLocal.y * 3.0);
  } else if (uMaterial == 5) {
    // Soft clumps of needles: two slow waves around and along the cone, no per-cell noise.
    float around = atan(vLocal.x, vLocal.z);
    albedo *= 0.86 + 0.08 * sin(around * 9.0 + vLocal.y * 7.0) + 0.06 * sin(around * 23.0 - vLocal.y * 15.0);
  }
  float sun = max(dot(n, uSunDirection), 0.0);
  vec3 ambient = mix(uGroundAmbient, uSkyAmbient, 0.5 + 0.5 * n.y);
  float contact = uMaterial == 1 ? 1.0 : mix(0.55, 1.0, smoothstep(0.0, 0.5, vWorld.y));
  vec3 colour = albedo * (uSunColour * sun + ambient) * contact;
  float distance = length(vWorld - uEye);
  float fog = 1.0 - exp(-pow(distance / 70.0, 2.0));
  outColour = vec4(mix(colour, uFogColour, clamp(fog, 0.0, 1.0)), 1.0);
}
