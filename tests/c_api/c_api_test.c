/* Exercises every entry point of the C ABI (standee/standee.h) from C: NULLs, bad indices,
 * missing and corrupt packages, and a real package from a file and from memory.
 * Usage: c_api_test PACKAGE.stdpkg [ANIMATED.stdpkg] (the second: the animated mannequin, for the
 * clip and drawing-frame entry points). Exit status 0 when every check passes. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "standee/standee.h"

static int failures = 0;

#define CHECK(condition)                                                                            \
  do {                                                                                              \
    if (!(condition)) {                                                                             \
      ++failures;                                                                                   \
      fprintf(stderr, "%s:%d: check failed: %s (last error: %s)\n", __FILE__, __LINE__, #condition, \
              standee_last_error());                                                                \
    }                                                                                               \
  } while (0)

static unsigned char* readAll(const char* path, size_t* size) {
  FILE* file = fopen(path, "rb");
  if (!file) return NULL;
  fseek(file, 0, SEEK_END);
  long length = ftell(file);
  fseek(file, 0, SEEK_SET);
  unsigned char* data = (unsigned char*)malloc((size_t)length);
  if (data && fread(data, 1, (size_t)length, file) != (size_t)length) {
    free(data);
    data = NULL;
  }
  fclose(file);
  *size = (size_t)length;
  return data;
}

static void checkNulls(void) {
  StandeeCharacter* character = NULL;
  StandeeInstance* instance = NULL;
  int32_t count = 0, w = 0, h = 0;
  float ax = 0, ay = 0, ppu = 0, right[3], up[3];
  const char* name = NULL;
  StandeeImage image;
  StandeeAtlasRect rect;
  StandeePart part;
  CHECK(standee_character_load_file(NULL, &character) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(strlen(standee_last_error()) > 0);
  CHECK(standee_character_load_file("x.stdpkg", NULL) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_load_memory(NULL, 10, &character) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_load_memory("abc", 3, NULL) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_part_count(NULL, &count) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_part_name(NULL, 0, &name) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_drawing(NULL, 0, 0, &image) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_canvas(NULL, &w, &h, &ax, &ay, &ppu) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_page_count(NULL, &count) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_page(NULL, 0, &image) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_rect(NULL, 0, 0, &rect) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_create(NULL, &instance) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_set_camera(NULL, 0, 0, 1) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_set_angles(NULL, 0, 0) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_update(NULL) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_part_count(NULL, &count) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_part(NULL, 0, &part) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_billboard(NULL, right, up) == STANDEE_ERROR_INVALID_ARGUMENT);
  float duration = 0;
  int32_t mode = 0;
  StandeeAtlasRect frameRect;
  CHECK(standee_character_clip_count(NULL, &count) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_clip_info(NULL, 0, &name, &duration, &mode) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_find_clip(NULL, "walk", &count) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_drawing_count(NULL, 0, 0, &count) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_frame_drawing(NULL, 0, 0, 0, &image) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_frame_atlas_rect(NULL, 0, 0, 0, &frameRect) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_set_clip(NULL, 0) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_set_clip_time(NULL, 0.0) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_part_drawing(NULL, 0, &count) == STANDEE_ERROR_INVALID_ARGUMENT);
  standee_character_release(NULL);
  standee_instance_release(NULL);
}

static void checkBadPackages(const unsigned char* good, size_t size) {
  StandeeCharacter* character = NULL;
  CHECK(standee_character_load_file("/nonexistent/character.stdpkg", &character) == STANDEE_ERROR_IO);
  CHECK(character == NULL);
  CHECK(strstr(standee_last_error(), "nonexistent") != NULL);
  CHECK(standee_character_load_memory("garbage", 7, &character) == STANDEE_ERROR_FORMAT);
  /* Truncated at several places. */
  size_t cuts[4] = {9, 40, size / 2, size - 1};
  for (int i = 0; i < 4; ++i) {
    CHECK(standee_character_load_memory(good, cuts[i], &character) == STANDEE_ERROR_FORMAT);
    CHECK(character == NULL);
  }
  /* A newer version. */
  unsigned char* copy = (unsigned char*)malloc(size);
  memcpy(copy, good, size);
  copy[8] = 99;
  CHECK(standee_character_load_memory(copy, size, &character) == STANDEE_ERROR_FORMAT);
  CHECK(strstr(standee_last_error(), "newer") != NULL);
  /* An absurd entry count. */
  memcpy(copy, good, size);
  copy[12] = 0xff;
  copy[13] = 0xff;
  copy[14] = 0xff;
  CHECK(standee_character_load_memory(copy, size, &character) == STANDEE_ERROR_FORMAT);
  free(copy);
  /* A hand-made package whose entry walks out of the package folder. */
  unsigned char hostile[64];
  size_t at = 0;
  const char magic[8] = {'S', 'T', 'D', 'P', 'K', 'G', '\0', '\1'};
  memcpy(hostile, magic, 8);
  at = 8;
  uint32_t version = 1, count = 1, nameLength = 11;
  uint64_t entrySize = 0;
  memcpy(hostile + at, &version, 4);
  at += 4;
  memcpy(hostile + at, &count, 4);
  at += 4;
  memcpy(hostile + at, &nameLength, 4);
  at += 4;
  memcpy(hostile + at, "../evil.png", 11);
  at += 11;
  memcpy(hostile + at, &entrySize, 8);
  at += 8;
  CHECK(standee_character_load_memory(hostile, at, &character) == STANDEE_ERROR_FORMAT);
  CHECK(strstr(standee_last_error(), "unsafe") != NULL);
}

/* The atlas: pages within the size limit, every drawing's rectangle inside its page and holding
 * exactly the drawing's pixels, absent parts without one, no two rectangles closer than the
 * padding, and NULL or out-of-range arguments refused. */
static void checkAtlas(StandeeCharacter* character, int32_t parts) {
  int32_t pages = -1;
  StandeeImage page, drawing;
  StandeeAtlasRect rect;
  CHECK(standee_character_atlas_page_count(character, &pages) == STANDEE_OK);
  CHECK(pages >= 1 && pages <= 4);
  CHECK(standee_character_atlas_page_count(character, NULL) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_page(character, 0, NULL) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_page(character, -1, &page) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_page(character, pages, &page) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_rect(character, 0, 0, NULL) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_rect(character, parts, 0, &rect) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_rect(character, 0, -1, &rect) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_atlas_rect(character, 0, 8, &rect) == STANDEE_ERROR_INVALID_ARGUMENT);
  for (int32_t i = 0; i < pages; ++i) {
    CHECK(standee_character_atlas_page(character, i, &page) == STANDEE_OK);
    CHECK(page.width > 0 && page.height > 0 && page.width <= 4096 && page.height <= 4096 && page.rgba != NULL);
    const uint8_t* first = page.rgba;
    CHECK(standee_character_atlas_page(character, i, &page) == STANDEE_OK && page.rgba == first); /* stable */
  }
  enum { kMaxRects = 19 * 8 };
  StandeeAtlasRect seen[kMaxRects];
  int seenCount = 0, absent = 0;
  for (int32_t p = 0; p < parts; ++p) {
    for (int32_t v = 0; v < 8; ++v) {
      CHECK(standee_character_atlas_rect(character, p, v, &rect) == STANDEE_OK);
      CHECK(standee_character_drawing(character, p, v, &drawing) == STANDEE_OK);
      if (drawing.width == 0) {
        CHECK(rect.page == -1 && rect.width == 0 && rect.height == 0);
        ++absent;
        continue;
      }
      CHECK(rect.page >= 0 && rect.page < pages);
      CHECK(rect.width == drawing.width && rect.height == drawing.height);
      if (rect.page < 0 || rect.page >= pages || rect.width != drawing.width || rect.height != drawing.height) continue;
      CHECK(standee_character_atlas_page(character, rect.page, &page) == STANDEE_OK);
      CHECK(rect.x >= 0 && rect.y >= 0 && rect.x + rect.width <= page.width && rect.y + rect.height <= page.height);
      int same = 1;
      for (int32_t y = 0; y < rect.height && same; ++y) {
        same = memcmp(page.rgba + ((size_t)(rect.y + y) * (size_t)page.width + (size_t)rect.x) * 4,
                      drawing.rgba + (size_t)y * (size_t)drawing.width * 4, (size_t)rect.width * 4) == 0;
      }
      CHECK(same);
      for (int k = 0; k < seenCount; ++k) {
        const StandeeAtlasRect* o = &seen[k];
        const int apart = o->page != rect.page || rect.x >= o->x + o->width + 2 || o->x >= rect.x + rect.width + 2 ||
                          rect.y >= o->y + o->height + 2 || o->y >= rect.y + rect.height + 2;
        CHECK(apart);
      }
      if (seenCount < kMaxRects) seen[seenCount++] = rect;
    }
  }
  CHECK(seenCount > 0 && absent > 0);
}

static void checkCharacter(StandeeCharacter* character) {
  int32_t parts = 0, w = 0, h = 0;
  float ax = 0, ay = 0, ppu = 0;
  const char* name = NULL;
  StandeeImage image;
  CHECK(standee_character_part_count(character, &parts) == STANDEE_OK);
  CHECK(parts == 19);
  CHECK(standee_character_part_name(character, 0, &name) == STANDEE_OK && name && strlen(name) > 0);
  CHECK(standee_character_part_name(character, parts, &name) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_drawing(character, 0, 0, &image) == STANDEE_OK);
  CHECK(image.width > 0 && image.height > 0 && image.rgba != NULL);
  CHECK(standee_character_drawing(character, 0, 8, &image) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_drawing(character, -1, 0, &image) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_character_canvas(character, &w, &h, &ax, &ay, &ppu) == STANDEE_OK);
  CHECK(w == 480 && h == 720 && ppu > 0 && ax > 0 && ay > 0);
  checkAtlas(character, parts);

  StandeeInstance* instance = NULL;
  StandeePart part;
  int32_t count = -1;
  CHECK(standee_instance_create(character, &instance) == STANDEE_OK && instance != NULL);
  CHECK(standee_instance_part_count(instance, &count) == STANDEE_OK && count == 0); /* before update */
  CHECK(standee_instance_part(instance, 0, &part) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_set_angles(instance, NAN, 0) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_set_camera(instance, INFINITY, 0, 1) == STANDEE_ERROR_INVALID_ARGUMENT);
  /* At a zone centre every part is half-way through its transition. */
  CHECK(standee_instance_set_angles(instance, 22.5f, 0) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(standee_instance_part_count(instance, &count) == STANDEE_OK && count == parts);
  int previousOrder = -1000000;
  for (int32_t i = 0; i < count; ++i) {
    CHECK(standee_instance_part(instance, i, &part) == STANDEE_OK);
    CHECK(fabsf(part.t - 0.5f) < 1e-5f);
    CHECK(part.source_view == 0 && part.target_view == 1);
    CHECK(part.draw_order >= previousOrder); /* back to front */
    previousOrder = part.draw_order;
    CHECK(part.layer_count >= 1 && part.layers != NULL);
    for (int32_t k = 0; k < part.index_count; ++k) CHECK(part.indices[k] < (uint32_t)part.vertex_count);
    for (int32_t l = 0; l < part.layer_count; ++l) {
      CHECK(part.layers[l].first_index >= 0 &&
            part.layers[l].first_index + part.layers[l].index_count <= part.index_count);
    }
  }
  CHECK(standee_instance_part(instance, count, &part) == STANDEE_ERROR_INVALID_ARGUMENT);
  /* From a camera straight in front: the front view itself. */
  CHECK(standee_instance_set_camera(instance, 0.0f, 1.0f, 3.0f) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(standee_instance_part(instance, 0, &part) == STANDEE_OK && part.t == 0.0f && part.source_view == 0);
  float right[3], up[3];
  CHECK(standee_instance_billboard(instance, right, up) == STANDEE_OK);
  CHECK(fabsf(right[0] - 1.0f) < 1e-5f && fabsf(up[1]) > 0.9f);
  standee_instance_release(instance);
}

/* The position of the first vertex of the part named `name` in the current frame (x, y). */
static int firstVertex(const StandeeCharacter* character, const StandeeInstance* instance, const char* name, float* x,
                       float* y, int32_t* drawing, float* opacity) {
  int32_t count = 0;
  CHECK(standee_instance_part_count(instance, &count) == STANDEE_OK);
  for (int32_t i = 0; i < count; ++i) {
    StandeePart part;
    const char* partName = NULL;
    CHECK(standee_instance_part(instance, i, &part) == STANDEE_OK);
    CHECK(standee_character_part_name(character, part.part, &partName) == STANDEE_OK);
    if (strcmp(partName, name) != 0 || part.vertex_count == 0) continue;
    *x = part.vertices[0].x;
    *y = part.vertices[0].y;
    *opacity = part.layer_count > 0 ? part.layers[part.layer_count - 1].opacity : 0.0f;
    CHECK(standee_instance_part_drawing(instance, i, drawing) == STANDEE_OK);
    return 1;
  }
  return 0;
}

/* Clips and drawing frames on the animated mannequin: list the clips, play one, see the limbs
 * move and the eyes swap drawings, and the rest pose come back without a clip. */
static void checkAnimated(const char* path) {
  StandeeCharacter* character = NULL;
  CHECK(standee_character_load_file(path, &character) == STANDEE_OK && character != NULL);
  if (!character) return;
  int32_t clips = 0, walk = -1, idle = -1, mode = -1;
  CHECK(standee_character_clip_count(character, &clips) == STANDEE_OK && clips == 2);
  CHECK(standee_character_find_clip(character, "walk", &walk) == STANDEE_OK);
  CHECK(standee_character_find_clip(character, "idle", &idle) == STANDEE_OK && idle != walk);
  CHECK(standee_character_find_clip(character, "dance", &mode) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(standee_last_error(), "dance") != NULL);
  const char* name = NULL;
  float duration = 0;
  CHECK(standee_character_clip_info(character, walk, &name, &duration, &mode) == STANDEE_OK);
  CHECK(name != NULL && strcmp(name, "walk") == 0 && fabsf(duration - 1.0f) < 1e-6f && mode == STANDEE_CLIP_LOOP);
  CHECK(standee_character_clip_info(character, clips, &name, &duration, &mode) == STANDEE_ERROR_INVALID_ARGUMENT);
  /* The eyes have two drawings in the front view (open, shut), the head one. */
  int32_t parts = 0, eye = -1, head = -1, drawings = 0;
  CHECK(standee_character_part_count(character, &parts) == STANDEE_OK);
  for (int32_t p = 0; p < parts; ++p) {
    CHECK(standee_character_part_name(character, p, &name) == STANDEE_OK);
    if (strcmp(name, "eye_r") == 0) eye = p;
    if (strcmp(name, "head") == 0) head = p;
  }
  CHECK(eye >= 0 && head >= 0);
  CHECK(standee_character_drawing_count(character, eye, 0, &drawings) == STANDEE_OK && drawings == 2);
  CHECK(standee_character_drawing_count(character, head, 0, &drawings) == STANDEE_OK && drawings == 1);
  StandeeImage open, shut;
  StandeeAtlasRect openRect, shutRect;
  CHECK(standee_character_frame_drawing(character, eye, 0, 0, &open) == STANDEE_OK && open.rgba != NULL);
  CHECK(standee_character_frame_drawing(character, eye, 0, 1, &shut) == STANDEE_OK && shut.rgba != NULL);
  CHECK(open.rgba != shut.rgba && open.width == shut.width);
  CHECK(standee_character_frame_atlas_rect(character, eye, 0, 0, &openRect) == STANDEE_OK && openRect.page >= 0);
  CHECK(standee_character_frame_atlas_rect(character, eye, 0, 1, &shutRect) == STANDEE_OK && shutRect.page >= 0);
  CHECK(openRect.x != shutRect.x || openRect.y != shutRect.y || openRect.page != shutRect.page);
  CHECK(standee_character_frame_atlas_rect(character, eye, 0, -1, &shutRect) == STANDEE_ERROR_INVALID_ARGUMENT);

  StandeeInstance* instance = NULL;
  CHECK(standee_instance_create(character, &instance) == STANDEE_OK && instance != NULL);
  if (!instance) {
    standee_character_release(character);
    return;
  }
  CHECK(standee_instance_set_clip(instance, clips) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_set_clip(instance, -2) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_set_clip_time(instance, NAN) == STANDEE_ERROR_INVALID_ARGUMENT);
  float restX = 0, restY = 0, x0 = 0, y0 = 0, x5 = 0, y5 = 0, opacity = 0;
  int32_t drawing = -1;
  /* The side view: the walk swings the foot forward and back. */
  CHECK(standee_instance_set_angles(instance, 90.0f, 0) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(firstVertex(character, instance, "foot_l", &restX, &restY, &drawing, &opacity));
  CHECK(standee_instance_set_clip(instance, walk) == STANDEE_OK);
  CHECK(standee_instance_set_clip_time(instance, 0.0) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(firstVertex(character, instance, "foot_l", &x0, &y0, &drawing, &opacity));
  CHECK(standee_instance_set_clip_time(instance, 0.5) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(firstVertex(character, instance, "foot_l", &x5, &y5, &drawing, &opacity));
  CHECK(fabsf(x0 - x5) > 20.0f); /* a 44 degree swing of a 0.9 m leg at 360 px/m */
  CHECK(fabsf(x0 - restX) > 5.0f);
  /* A whole cycle later: the same pose (a loop). */
  CHECK(standee_instance_set_clip_time(instance, 1.5) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  float x15 = 0, y15 = 0;
  CHECK(firstVertex(character, instance, "foot_l", &x15, &y15, &drawing, &opacity));
  CHECK(fabsf(x15 - x5) < 1e-3f && fabsf(y15 - y5) < 1e-3f);
  /* Idle in front: the eyes are shut (drawing 1) at 2.3 s, open at 1 s. */
  CHECK(standee_instance_set_angles(instance, 0.0f, 0) == STANDEE_OK);
  CHECK(standee_instance_set_clip(instance, idle) == STANDEE_OK);
  CHECK(standee_instance_set_clip_time(instance, 2.3) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(firstVertex(character, instance, "eye_r", &x0, &y0, &drawing, &opacity) && drawing == 1);
  CHECK(standee_instance_set_clip_time(instance, 1.0) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(firstVertex(character, instance, "eye_r", &x0, &y0, &drawing, &opacity) && drawing == 0);
  /* No clip: the rest pose again, exactly. */
  CHECK(standee_instance_set_angles(instance, 90.0f, 0) == STANDEE_OK);
  CHECK(standee_instance_set_clip(instance, -1) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(firstVertex(character, instance, "foot_l", &x0, &y0, &drawing, &opacity));
  CHECK(x0 == restX && y0 == restY && drawing == 0);
  standee_instance_release(instance);
  standee_character_release(character);
}

#if STANDEE_ABI_VERSION >= 4
/* ABI 4: the release, the formats read, the log. */
struct LogRecord {
  int errors, infos;
  char last[512];
};

static void recordLog(int32_t level, const char* message, void* user) {
  struct LogRecord* record = (struct LogRecord*)user;
  if (level == STANDEE_LOG_ERROR) ++record->errors;
  if (level == STANDEE_LOG_INFO) ++record->infos;
  snprintf(record->last, sizeof record->last, "%s", message);
}

static void checkAbi4(const char* package) {
  char expected[32];
  snprintf(expected, sizeof expected, "%d.%d.%d", STANDEE_VERSION_MAJOR, STANDEE_VERSION_MINOR, STANDEE_VERSION_PATCH);
  CHECK(strcmp(standee_version_string(), expected) == 0);
  CHECK(standee_version() == STANDEE_VERSION);

  StandeeFormatVersions versions;
  memset(&versions, 0, sizeof versions);
  CHECK(standee_format_versions(&versions) == STANDEE_ERROR_INVALID_ARGUMENT); /* struct_size unset */
  versions.struct_size = sizeof versions;
  CHECK(standee_format_versions(&versions) == STANDEE_OK);
  CHECK(versions.package_oldest == 1 && versions.package_newest >= 3 && versions.project_newest >= 2);
  CHECK(versions.build_index_newest >= 1 && versions.transition_newest >= 4);
  /* A caller whose struct ends earlier (an older header) gets only the fields it has. */
  StandeeFormatVersions shorter;
  memset(&shorter, 0x5a, sizeof shorter);
  shorter.struct_size = (uint32_t)offsetof(StandeeFormatVersions, build_index_newest);
  CHECK(standee_format_versions(&shorter) == STANDEE_OK);
  CHECK(shorter.package_newest == versions.package_newest && shorter.project_newest == versions.project_newest);
  CHECK(shorter.build_index_newest == 0x5a5a5a5a && shorter.transition_newest == 0x5a5a5a5a);

  struct LogRecord record = {0, 0, ""};
  standee_set_log_function(recordLog, &record);
  StandeeCharacter* character = NULL;
  CHECK(standee_character_load_file("/nonexistent/x.stdpkg", &character) != STANDEE_OK);
  CHECK(record.errors == 1 && strcmp(record.last, standee_last_error()) == 0);
  CHECK(standee_character_load_file(package, &character) == STANDEE_OK);
  CHECK(record.infos == 1 && strstr(record.last, "parts") != NULL);
  standee_character_release(character);
  standee_set_log_function(NULL, NULL);
  CHECK(standee_character_load_file("/nonexistent/x.stdpkg", &character) != STANDEE_OK);
  CHECK(record.errors == 1); /* no log function: nothing logged */
}
#endif

#if STANDEE_ABI_VERSION >= 5
/* ABI 5: each part's plane; without ξ overrides (the mannequin has none) it is the character's. */
static void checkAbi5(const char* package) {
  StandeeCharacter* character = NULL;
  StandeeInstance* instance = NULL;
  CHECK(standee_character_load_file(package, &character) == STANDEE_OK);
  CHECK(standee_instance_create(character, &instance) == STANDEE_OK);
  float right[3], up[3], partRight[3], partUp[3];
  CHECK(standee_instance_part_billboard(instance, 0, partRight, partUp) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_set_angles(instance, 40.0f, 25.0f) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(standee_instance_billboard(instance, right, up) == STANDEE_OK);
  CHECK(fabsf(up[1] - 1.0f) < 1e-6f); /* the mannequin's ξ is 0: its plane stands upright from above too */
  int32_t count = 0;
  CHECK(standee_instance_part_count(instance, &count) == STANDEE_OK && count > 0);
  for (int32_t i = 0; i < count; ++i) {
    CHECK(standee_instance_part_billboard(instance, i, partRight, partUp) == STANDEE_OK);
    for (int k = 0; k < 3; ++k) CHECK(fabsf(partRight[k] - right[k]) < 1e-6f && fabsf(partUp[k] - up[k]) < 1e-6f);
  }
  CHECK(standee_instance_part_billboard(instance, count, partRight, partUp) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_part_billboard(NULL, 0, partRight, partUp) == STANDEE_ERROR_INVALID_ARGUMENT);
  standee_instance_release(instance);
  standee_character_release(character);
}
#endif

#if STANDEE_ABI_VERSION >= 6
/* ABI 6: a part's plane with its shift. The plane is part_billboard's, shift_x the part's
 * parallax_px; shift_y, the vertical parallax, is 0 at elevation 0, not 0 for some part from
 * above, and changes sign with the elevation (sin e over the even cos(e - ξe)). */
static void partShifts(StandeeInstance* instance, float azimuth, float elevation, float* shiftY, int32_t* count) {
  CHECK(standee_instance_set_angles(instance, azimuth, elevation) == STANDEE_OK);
  CHECK(standee_instance_update(instance) == STANDEE_OK);
  CHECK(standee_instance_part_count(instance, count) == STANDEE_OK && *count > 0 && *count <= 64);
  for (int32_t i = 0; i < *count && i < 64; ++i) {
    StandeePartPlane plane;
    memset(&plane, 0, sizeof plane);
    plane.struct_size = sizeof plane;
    CHECK(standee_instance_part_plane(instance, i, &plane) == STANDEE_OK);
    float right[3], up[3];
    StandeePart part;
    CHECK(standee_instance_part_billboard(instance, i, right, up) == STANDEE_OK);
    CHECK(standee_instance_part(instance, i, &part) == STANDEE_OK);
    for (int k = 0; k < 3; ++k) CHECK(plane.right[k] == right[k] && plane.up[k] == up[k]);
    CHECK(plane.shift_x_px == part.parallax_px);
    if (part.part >= 0 && part.part < 64) shiftY[part.part] = plane.shift_y_px;
  }
}

static void checkAbi6(const char* package) {
  StandeeCharacter* character = NULL;
  StandeeInstance* instance = NULL;
  CHECK(standee_character_load_file(package, &character) == STANDEE_OK);
  CHECK(standee_instance_create(character, &instance) == STANDEE_OK);
  StandeePartPlane plane;
  memset(&plane, 0, sizeof plane);
  plane.struct_size = sizeof plane;
  CHECK(standee_instance_part_plane(instance, 0, &plane) == STANDEE_ERROR_INVALID_ARGUMENT); /* no update yet */
  float level[64] = {0}, above[64] = {0}, below[64] = {0};
  int32_t count = 0;
  partShifts(instance, 40.0f, 0.0f, level, &count);
  partShifts(instance, 40.0f, 25.0f, above, &count);
  partShifts(instance, 40.0f, -25.0f, below, &count);
  int moved = 0;
  for (int32_t i = 0; i < count && i < 64; ++i) {
    CHECK(level[i] == 0.0f);
    CHECK(fabsf(above[i] + below[i]) < 1e-4f);
    moved += fabsf(above[i]) > 0.5f;
  }
  CHECK(moved > 0);
  plane.struct_size = sizeof(uint32_t) + 6 * sizeof(float); /* no room for the shifts */
  CHECK(standee_instance_part_plane(instance, 0, &plane) == STANDEE_ERROR_INVALID_ARGUMENT);
  plane.struct_size = sizeof plane;
  CHECK(standee_instance_part_plane(instance, count, &plane) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_part_plane(NULL, 0, &plane) == STANDEE_ERROR_INVALID_ARGUMENT);
  CHECK(standee_instance_part_plane(instance, 0, NULL) == STANDEE_ERROR_INVALID_ARGUMENT);
  standee_instance_release(instance);
  standee_character_release(character);
}
#endif

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    fprintf(stderr, "usage: c_api_test PACKAGE.stdpkg [ANIMATED.stdpkg]\n");
    return 2;
  }
  /* The ABI policy: a caller built against version N runs on any library of version >= N. */
  CHECK(standee_abi_version() >= STANDEE_ABI_VERSION);
  checkNulls();
  size_t size = 0;
  unsigned char* bytes = readAll(argv[1], &size);
  CHECK(bytes != NULL);
  if (!bytes) return 1;
  checkBadPackages(bytes, size);
  StandeeCharacter* fromFile = NULL;
  CHECK(standee_character_load_file(argv[1], &fromFile) == STANDEE_OK && fromFile != NULL);
  if (fromFile) checkCharacter(fromFile);
  StandeeCharacter* fromMemory = NULL;
  CHECK(standee_character_load_memory(bytes, size, &fromMemory) == STANDEE_OK && fromMemory != NULL);
  free(bytes); /* the library copied what it needs */
  if (fromMemory) checkCharacter(fromMemory);
  standee_character_release(fromFile);
  standee_character_release(fromMemory);
  if (argc == 3) checkAnimated(argv[2]);
#if STANDEE_ABI_VERSION >= 4
  checkAbi4(argv[1]);
#endif
#if STANDEE_ABI_VERSION >= 5
  checkAbi5(argv[1]);
#endif
#if STANDEE_ABI_VERSION >= 6
  checkAbi6(argv[1]);
#endif
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  return failures ? 1 : 0;
}
