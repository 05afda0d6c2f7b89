/* Standee from plain C: load a character package, turn the camera once around it and print what
 * an engine would draw at each step (parts, vertices, layers, and a checksum of the draw data),
 * then the cost of a frame. No window and no GPU: the smallest program that links the runtime
 * through its C ABI, and the one CI builds against the installed copy (docs/engines.md).
 *
 *   orbit PACKAGE.stdpkg [STEPS]
 *
 * MIT licence, like the runtime (LICENSE beside this file). */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <standee/standee.h>

static int fail(const char* what) {
  fprintf(stderr, "orbit: %s: %s\n", what, standee_last_error());
  return 1;
}

/* FNV-1a over the bytes of the draw data, so two builds of this program can be compared. */
static uint64_t hashBytes(uint64_t h, const void* data, size_t size) {
  const unsigned char* bytes = (const unsigned char*)data;
  for (size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

static double seconds(void) {
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  return (double)now.tv_sec + 1e-9 * (double)now.tv_nsec;
}

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    fprintf(stderr, "usage: orbit PACKAGE.stdpkg [STEPS]\n");
    return 2;
  }
  const int steps = argc == 3 ? atoi(argv[2]) : 8;
  if (steps < 1 || steps > 3600) {
    fprintf(stderr, "orbit: STEPS must be from 1 to 3600\n");
    return 2;
  }
  /* A library older than the header this program was built with may lack entry points. */
  if (standee_abi_version() < STANDEE_ABI_VERSION) {
    fprintf(stderr, "orbit: the Standee library has ABI %d, this program needs %d\n", (int)standee_abi_version(),
            STANDEE_ABI_VERSION);
    return 1;
  }
  printf("standee %s (ABI %d)\n", standee_version_string(), (int)standee_abi_version());

  StandeeCharacter* character = NULL;
  if (standee_character_load_file(argv[1], &character) != STANDEE_OK) return fail(argv[1]);
  StandeeInstance* instance = NULL;
  if (standee_instance_create(character, &instance) != STANDEE_OK) return fail("standee_instance_create");

  for (int step = 0; step < steps; ++step) {
    const float azimuth = -180.0f + 360.0f * (float)step / (float)steps;
    if (standee_instance_set_angles(instance, azimuth, 10.0f) != STANDEE_OK) return fail("set_angles");
    if (standee_instance_update(instance) != STANDEE_OK) return fail("update");
    int32_t parts = 0;
    standee_instance_part_count(instance, &parts);
    long vertices = 0, layers = 0;
    uint64_t h = 1469598103934665603ull;
    for (int32_t i = 0; i < parts; ++i) {
      StandeePart part;
      if (standee_instance_part(instance, i, &part) != STANDEE_OK) return fail("part");
      vertices += part.vertex_count;
      layers += part.layer_count;
      h = hashBytes(h, &part.part, sizeof part.part);
      h = hashBytes(h, &part.t, sizeof part.t);
      h = hashBytes(h, &part.parallax_px, sizeof part.parallax_px);
      h = hashBytes(h, part.vertices, sizeof(StandeeVertex) * (size_t)part.vertex_count);
      h = hashBytes(h, part.indices, sizeof(uint32_t) * (size_t)part.index_count);
      h = hashBytes(h, part.layers, sizeof(StandeeLayer) * (size_t)part.layer_count);
    }
    printf("azimuth %7.2f: %d parts, %ld vertices, %ld layers, draw data %016llx\n", azimuth, (int)parts, vertices,
           layers, (unsigned long long)h);
  }

  /* The runtime's share of a frame (evaluation only; an engine adds its draw calls): over a whole
   * orbit, and around the front / front_right boundary (22.5 degrees +- 5: inside its transition
   * zone when the character's zone half-width is at least 5 degrees), where parts morph. */
  const int frames = 360;
  double start = seconds();
  for (int f = 0; f < frames; ++f) {
    standee_instance_set_angles(instance, -180.0f + (float)f, 10.0f);
    standee_instance_update(instance);
  }
  const double orbit = 1e3 * (seconds() - start) / frames;
  start = seconds();
  for (int f = 0; f < frames; ++f) {
    standee_instance_set_angles(instance, 17.5f + 10.0f * (float)f / (float)frames, 10.0f);
    standee_instance_update(instance);
  }
  const double zone = 1e3 * (seconds() - start) / frames;
  printf("evaluation: %.3f ms a frame over an orbit, %.3f ms at 17.5 to 27.5 degrees (means of %d)\n", orbit, zone,
         frames);

  standee_instance_release(instance);
  standee_character_release(character);
  return 0;
}
