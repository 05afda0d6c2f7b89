#version 330 core
// Props: sun (Lambert) plus hemisphere ambient, a contact darkening near the ground, surface
// detail per material, and distance fog toward the horizon colour (terrain.frag is the ground).
in vec3 vWorld;
in vec3 vNormal;
in vec3 vLocal;
uniform vec3 uColour;
// MATERIAL (defined when the program is built, one program per material: llvmpipe runs every
// branch of an if on a uniform): 0 plain, 1 wooden crate, 2 stone, 3 bark, 4 foliage.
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
#if MATERIAL == 1
  {
    // Planks along the box's local y, a darker frame at the edges of each face.
    vec3 q = abs(vLocal);
    float edge = max(max(min(q.x, q.y) , min(q.y, q.z)), min(q.x, q.z));
    float frame = smoothstep(0.40, 0.43, edge);
    float plank = smoothstep(0.46, 0.5, abs(fract(vLocal.y * 4.0 + 0.5) - 0.5) * 2.0);
    albedo *= (1.0 - 0.25 * frame) * (1.0 - 0.18 * plank) * (0.92 + 0.08 * hash(floor(vLocal * 8.0)));
  }
#elif MATERIAL == 2
  {
    float course = smoothstep(0.46, 0.5, abs(fract(vWorld.y * 2.5) - 0.5));
    albedo *= (1.0 - 0.15 * course) * (0.94 + 0.06 * hash(floor(vWorld * 6.0)));
  }
#elif MATERIAL == 3
  {
    albedo *= 0.85 + 0.15 * sin(atan(vLocal.x, vLocal.z) * 14.0 + vLocal.y * 3.0);
  }
#elif MATERIAL == 4
  {
    // Soft clumps of needles: two slow waves around and along the cone, no per-cell noise.
    float around = atan(vLocal.x, vLocal.z);
    albedo *= 0.86 + 0.08 * sin(around * 9.0 + vLocal.y * 7.0) + 0.06 * sin(around * 23.0 - vLocal.y * 15.0);
  }
#endif
  float sun = max(dot(n, uSunDirection), 0.0);
  // Props get more of the sky than the ground does: their shaded sides would read as black.
  vec3 ambient = 1.5 * mix(uGroundAmbient, uSkyAmbient, 0.5 + 0.5 * n.y);
  float contact = mix(0.55, 1.0, smoothstep(0.0, 0.5, vWorld.y));
  vec3 colour = albedo * (uSunColour * sun + ambient) * contact;
  float distance = length(vWorld - uEye);
  float fog = 1.0 - exp(-distance * distance * (1.0 / 4900.0));  // no pow(): slow on llvmpipe
  outColour = vec4(mix(colour, uFogColour, clamp(fog, 0.0, 1.0)), 1.0);
}
