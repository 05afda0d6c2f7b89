/* The Standee runtime's C ABI: for engines and bindings (Unity native plugins, Godot
 * GDExtension, ...). Opaque handles; every function returns a status and never throws; the
 * message of the last failure on this thread is standee_last_error(). Pointers returned by the
 * library stay valid until the next call that changes the object they belong to (for draw data:
 * the next standee_instance_update on that instance) or until the object is released.
 *
 * Coordinates: draw data vertices are canvas pixels (x right, y down) of the character; the
 * billboard transform (standee_instance_billboard) maps them onto the character's plane in the
 * world (metres, +y up, character at its origin facing +z). */
#ifndef STANDEE_STANDEE_H
#define STANDEE_STANDEE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define STANDEE_ABI_VERSION 2 /* 2: the atlas entry points */

typedef enum StandeeStatus {
  STANDEE_OK = 0,
  STANDEE_ERROR_INVALID_ARGUMENT = 1, /* a NULL handle or pointer, an index out of range */
  STANDEE_ERROR_IO = 2,               /* a file could not be read */
  STANDEE_ERROR_FORMAT = 3,           /* corrupt, newer or stale data */
  STANDEE_ERROR_OUT_OF_MEMORY = 4,
  STANDEE_ERROR_INTERNAL = 5
} StandeeStatus;

typedef struct StandeeCharacter StandeeCharacter; /* shared, read-only asset */
typedef struct StandeeInstance StandeeInstance;   /* per-character-in-the-scene state */

/* A drawing: straight-alpha RGBA8, row-major, top row first. */
typedef struct StandeeImage {
  int32_t width;
  int32_t height;
  const uint8_t* rgba;
} StandeeImage;

/* Where a drawing is in the character's texture atlas: its page and its rectangle there
 * (pixels, top-left origin). page = -1 (and a zero rectangle) when the part is absent. */
typedef struct StandeeAtlasRect {
  int32_t page;
  int32_t x;
  int32_t y;
  int32_t width;
  int32_t height;
} StandeeAtlasRect;

/* One vertex of a part's draw data: position (canvas pixels), UVs in the source and the target
 * drawing (pixels), margin coordinate m (fragments with m > the layer's cut threshold are
 * discarded). */
typedef struct StandeeVertex {
  float x, y;
  float u0, v0;
  float u1, v1;
  float m;
} StandeeVertex;

typedef enum StandeeLayerKind {
  STANDEE_LAYER_MORPH = 0,          /* both drawings, target weighted by blend */
  STANDEE_LAYER_SOURCE_MARGIN = 1,  /* source drawing, cut by m */
  STANDEE_LAYER_TARGET_MARGIN = 2,  /* target drawing, cut by m */
  STANDEE_LAYER_SOURCE_DRAWING = 3, /* whole source drawing (fades) */
  STANDEE_LAYER_TARGET_DRAWING = 4
} StandeeLayerKind;

typedef struct StandeeLayer {
  int32_t kind; /* StandeeLayerKind */
  int32_t first_index;
  int32_t index_count;
  float blend;
  float opacity;
  float cut_threshold; /* hidden when <= 0 */
} StandeeLayer;

/* One part of the current frame, in drawing order (back to front). */
typedef struct StandeePart {
  int32_t part;        /* index in the character */
  int32_t source_view; /* 0..7: front, front_right, right, rear_right, rear, rear_left, left, front_left */
  int32_t target_view; /* the next view */
  float t;             /* position in the transition zone, 0 outside */
  float parallax_px;   /* add to every vertex x */
  int32_t draw_order;
  const StandeeVertex* vertices;
  int32_t vertex_count;
  const uint32_t* indices;
  int32_t index_count;
  const StandeeLayer* layers;
  int32_t layer_count;
} StandeePart;

/* The library's ABI version (STANDEE_ABI_VERSION it was built with). */
int32_t standee_abi_version(void);
/* Message of the last failure on this thread ("" if none). Valid until the next call. */
const char* standee_last_error(void);

/* Loads a built project (.json) or a character package from a path, or a package from memory
 * (the bytes are copied). */
StandeeStatus standee_character_load_file(const char* path, StandeeCharacter** out);
StandeeStatus standee_character_load_memory(const void* data, size_t size, StandeeCharacter** out);
void standee_character_release(StandeeCharacter* character);
StandeeStatus standee_character_part_count(const StandeeCharacter* character, int32_t* out);
/* The part's name (UTF-8, owned by the character). */
StandeeStatus standee_character_part_name(const StandeeCharacter* character, int32_t part, const char** out);
/* A drawing; width = height = 0 when the part is absent in that view. */
StandeeStatus standee_character_drawing(const StandeeCharacter* character, int32_t part, int32_t view,
                                        StandeeImage* out);
/* The texture atlas: every drawing of the character on a few RGBA pages (at most 4096 pixels a
 * side, except a page holding a single larger drawing), 2 transparent pixels between drawings.
 * A drawing's UVs in its own pixels (StandeeVertex u, v) become page pixels by adding the
 * rectangle's x and y. A page's pixels are composed on the first call for that page and stay
 * valid, unchanged, until the character is released; callable from several threads. */
StandeeStatus standee_character_atlas_page_count(const StandeeCharacter* character, int32_t* out);
StandeeStatus standee_character_atlas_page(const StandeeCharacter* character, int32_t page, StandeeImage* out);
StandeeStatus standee_character_atlas_rect(const StandeeCharacter* character, int32_t part, int32_t view,
                                           StandeeAtlasRect* out);
/* Canvas size, and the canvas point that stands on the character's origin, and pixels per metre. */
StandeeStatus standee_character_canvas(const StandeeCharacter* character, int32_t* width, int32_t* height,
                                       float* anchor_x, float* anchor_y, float* pixels_per_unit);

StandeeStatus standee_instance_create(const StandeeCharacter* character, StandeeInstance** out);
void standee_instance_release(StandeeInstance* instance);
/* The camera, by position in the character's frame (the character at the origin facing +z). */
StandeeStatus standee_instance_set_camera(StandeeInstance* instance, float x, float y, float z);
/* Or directly by signed azimuth and elevation, degrees. */
StandeeStatus standee_instance_set_angles(StandeeInstance* instance, float azimuth_deg, float elevation_deg);
/* Evaluates the frame for the current camera. Allocates nothing. */
StandeeStatus standee_instance_update(StandeeInstance* instance);
StandeeStatus standee_instance_part_count(const StandeeInstance* instance, int32_t* out);
StandeeStatus standee_instance_part(const StandeeInstance* instance, int32_t index, StandeePart* out);
/* The plane of the current frame: world = origin + right * X + up * Y with X = (x + parallax - anchor_x) /
 * pixels_per_unit and Y = (anchor_y - y) / pixels_per_unit (3 floats each). */
StandeeStatus standee_instance_billboard(const StandeeInstance* instance, float right[3], float up[3]);

#ifdef __cplusplus
}
#endif

#endif /* STANDEE_STANDEE_H */
