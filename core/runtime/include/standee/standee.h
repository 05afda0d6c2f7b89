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
/* C naming (snake_case), not the C++ code's: checked by nothing else. NOLINTBEGIN(readability-identifier-naming) */

/* The release this header belongs to (CMake reads the project's version from these lines). */
#define STANDEE_VERSION_MAJOR 0
#define STANDEE_VERSION_MINOR 2
#define STANDEE_VERSION_PATCH 0
#define STANDEE_VERSION (STANDEE_VERSION_MAJOR * 10000 + STANDEE_VERSION_MINOR * 100 + STANDEE_VERSION_PATCH)

/* The ABI grows without breaking callers (docs/engines.md, "ABI policy"): functions and enum
 * values are only added, never changed or removed, and each addition moves STANDEE_ABI_VERSION
 * by one; a caller built against version N runs against any library >= N (check
 * standee_abi_version() at start-up). The structs of versions 1 to 3 are frozen as they are;
 * structs added since begin with `struct_size`, which the caller sets to sizeof: the library
 * writes only the fields that fit, so a struct can gain fields at its end. The shared library's
 * SONAME (libstandee_runtime.so.1) changes only if this promise is ever broken. */
/* 2: atlas; 3: clips and drawing frames; 4: versions, formats, log; 5: a part's own plane;
 * 6: a part's plane with its vertical parallax (standee_instance_part_plane). */
#define STANDEE_ABI_VERSION 6

/* Exported from the shared library; nothing else is (a version script hides the rest). */
#if defined(_WIN32)
#if defined(STANDEE_BUILDING_SHARED)
#define STANDEE_API __declspec(dllexport)
#elif defined(STANDEE_USING_SHARED)
#define STANDEE_API __declspec(dllimport)
#else
#define STANDEE_API
#endif
#elif defined(__GNUC__)
#define STANDEE_API __attribute__((visibility("default")))
#else
#define STANDEE_API
#endif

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

typedef enum StandeeClipMode {
  STANDEE_CLIP_LOOP = 0,      /* time wraps around the duration */
  STANDEE_CLIP_PING_PONG = 1, /* forward, then backward */
  STANDEE_CLIP_ONCE = 2       /* holds the last pose */
} StandeeClipMode;

/* The library's ABI version (STANDEE_ABI_VERSION it was built with). */
STANDEE_API int32_t standee_abi_version(void);
/* Message of the last failure on this thread ("" if none). Valid until the next call. */
STANDEE_API const char* standee_last_error(void);

/* The library's release, STANDEE_VERSION and "MAJOR.MINOR.PATCH" (ABI 4). */
STANDEE_API int32_t standee_version(void);
STANDEE_API const char* standee_version_string(void);

/* The file formats this library reads (ABI 4). Older package versions than `package_oldest` and
 * newer versions of any format than the `*_newest` values are refused with STANDEE_ERROR_FORMAT;
 * older projects, build indexes and transitions are read (migrated on load). */
typedef struct StandeeFormatVersions {
  uint32_t struct_size; /* set by the caller: sizeof(StandeeFormatVersions) */
  int32_t package_oldest;
  int32_t package_newest;     /* .stdpkg character packages */
  int32_t project_newest;     /* project JSON (standee-project) */
  int32_t build_index_newest; /* <project>.build/index.json */
  int32_t transition_newest;  /* built transition data (.sdt, also inside packages) */
} StandeeFormatVersions;
STANDEE_API StandeeStatus standee_format_versions(StandeeFormatVersions* out);

/* Where the library reports what happened (ABI 4): every failure (the message standee_last_error
 * returns, at STANDEE_LOG_ERROR) and every character loaded (at STANDEE_LOG_INFO). Called on the
 * thread of the call that logs, possibly several at once; NULL (the default) logs nothing. Set it
 * before other threads use the library. */
typedef enum StandeeLogLevel { STANDEE_LOG_ERROR = 0, STANDEE_LOG_WARNING = 1, STANDEE_LOG_INFO = 2 } StandeeLogLevel;
typedef void (*StandeeLogFunction)(int32_t level /* StandeeLogLevel */, const char* message, void* user);
STANDEE_API void standee_set_log_function(StandeeLogFunction function, void* user);

/* Loads a built project (.json) or a character package from a path, or a package from memory
 * (the bytes are copied). */
STANDEE_API StandeeStatus standee_character_load_file(const char* path, StandeeCharacter** out);
STANDEE_API StandeeStatus standee_character_load_memory(const void* data, size_t size, StandeeCharacter** out);
STANDEE_API void standee_character_release(StandeeCharacter* character);
STANDEE_API StandeeStatus standee_character_part_count(const StandeeCharacter* character, int32_t* out);
/* The part's name (UTF-8, owned by the character). */
STANDEE_API StandeeStatus standee_character_part_name(const StandeeCharacter* character, int32_t part,
                                                      const char** out);
/* A drawing; width = height = 0 when the part is absent in that view. */
STANDEE_API StandeeStatus standee_character_drawing(const StandeeCharacter* character, int32_t part, int32_t view,
                                                    StandeeImage* out);
/* The texture atlas: every drawing of the character on a few RGBA pages (at most 4096 pixels a
 * side, except a page holding a single larger drawing), 2 transparent pixels between drawings.
 * A drawing's UVs in its own pixels (StandeeVertex u, v) become page pixels by adding the
 * rectangle's x and y. A page's pixels are composed on the first call for that page and stay
 * valid, unchanged, until the character is released; callable from several threads. */
STANDEE_API StandeeStatus standee_character_atlas_page_count(const StandeeCharacter* character, int32_t* out);
STANDEE_API StandeeStatus standee_character_atlas_page(const StandeeCharacter* character, int32_t page,
                                                       StandeeImage* out);
STANDEE_API StandeeStatus standee_character_atlas_rect(const StandeeCharacter* character, int32_t part, int32_t view,
                                                       StandeeAtlasRect* out);
/* Canvas size, and the canvas point that stands on the character's origin, and pixels per metre. */
STANDEE_API StandeeStatus standee_character_canvas(const StandeeCharacter* character, int32_t* width, int32_t* height,
                                                   float* anchor_x, float* anchor_y, float* pixels_per_unit);

/* Animation clips (docs/animation.md): a clip poses the parts (the draw data's vertices move, the
 * layers' opacity fades) and swaps among the drawings of a part in a view (frame-by-frame art).
 * Clip indices are 0 .. count - 1; the name is UTF-8, owned by the character. */
STANDEE_API StandeeStatus standee_character_clip_count(const StandeeCharacter* character, int32_t* out);
STANDEE_API StandeeStatus standee_character_clip_info(const StandeeCharacter* character, int32_t clip,
                                                      const char** name, float* duration_s,
                                                      int32_t* mode /* StandeeClipMode */);
/* The index of the clip with this name; STANDEE_ERROR_INVALID_ARGUMENT if there is none. */
STANDEE_API StandeeStatus standee_character_find_clip(const StandeeCharacter* character, const char* name,
                                                      int32_t* out);
/* How many drawings a part has in a view (1 + its frames; 0 when absent), and drawing `drawing`
 * of them: its pixels and its atlas rectangle. Like the runtime, an index past the view's last
 * drawing gives the last one. Drawing 0 is standee_character_drawing / _atlas_rect's. */
STANDEE_API StandeeStatus standee_character_drawing_count(const StandeeCharacter* character, int32_t part, int32_t view,
                                                          int32_t* out);
STANDEE_API StandeeStatus standee_character_frame_drawing(const StandeeCharacter* character, int32_t part, int32_t view,
                                                          int32_t drawing, StandeeImage* out);
STANDEE_API StandeeStatus standee_character_frame_atlas_rect(const StandeeCharacter* character, int32_t part,
                                                             int32_t view, int32_t drawing, StandeeAtlasRect* out);

STANDEE_API StandeeStatus standee_instance_create(const StandeeCharacter* character, StandeeInstance** out);
STANDEE_API void standee_instance_release(StandeeInstance* instance);
/* The camera, by position in the character's frame (the character at the origin facing +z). */
STANDEE_API StandeeStatus standee_instance_set_camera(StandeeInstance* instance, float x, float y, float z);
/* Or directly by signed azimuth and elevation, degrees. */
STANDEE_API StandeeStatus standee_instance_set_angles(StandeeInstance* instance, float azimuth_deg,
                                                      float elevation_deg);
/* The clip the instance plays (-1: none, the rest pose; the default) and the time in seconds since
 * it started (wrapped, reflected or held by the clip's mode). Both apply from the next update. */
STANDEE_API StandeeStatus standee_instance_set_clip(StandeeInstance* instance, int32_t clip);
STANDEE_API StandeeStatus standee_instance_set_clip_time(StandeeInstance* instance, double seconds);
/* Evaluates the frame for the current camera (and clip). Allocates nothing. */
STANDEE_API StandeeStatus standee_instance_update(StandeeInstance* instance);
STANDEE_API StandeeStatus standee_instance_part_count(const StandeeInstance* instance, int32_t* out);
STANDEE_API StandeeStatus standee_instance_part(const StandeeInstance* instance, int32_t index, StandeePart* out);
/* The drawing index a part of the current frame shows (0 without a clip): the UVs of its draw
 * data are in that drawing of the source and target views (standee_character_frame_atlas_rect). */
STANDEE_API StandeeStatus standee_instance_part_drawing(const StandeeInstance* instance, int32_t index,
                                                        int32_t* drawing);
/* The plane of the current frame: world = origin + right * X + up * Y with X = (x + parallax - anchor_x) /
 * pixels_per_unit and Y = (anchor_y - y) / pixels_per_unit (3 floats each). `up` leans back toward a
 * camera above by the character's ξ times the elevation. */
STANDEE_API StandeeStatus standee_instance_billboard(const StandeeInstance* instance, float right[3], float up[3]);
/* The plane of one part of the current frame (ABI 5): as standee_instance_billboard, leaning by the
 * part's own ξ, which a part may override (a head that tilts toward the camera more than the body).
 * Draw each part on its plane. */
STANDEE_API StandeeStatus standee_instance_part_billboard(const StandeeInstance* instance, int32_t index,
                                                          float right[3], float up[3]);

/* Where one part of the current frame lies (ABI 6): its plane, as standee_instance_part_billboard
 * gives it, and its layers' shift on that plane, both in canvas pixels. A canvas point (x, y) of
 * the part lands at
 *   origin + right * (x + shift_x_px - anchor_x) / pixels_per_unit + up * (anchor_y - (y + shift_y_px)) /
 * pixels_per_unit. shift_x_px is StandeePart's parallax_px; shift_y_px is the vertical parallax of a camera above or
 * below (0 at elevation 0, or when the character switches it off): a caller that ignores it draws what ABI 5 drew. */
typedef struct StandeePartPlane {
  uint32_t struct_size; /* set by the caller: sizeof(StandeePartPlane) */
  float right[3];
  float up[3];
  float shift_x_px;
  float shift_y_px;
} StandeePartPlane;
STANDEE_API StandeeStatus standee_instance_part_plane(const StandeeInstance* instance, int32_t index,
                                                      StandeePartPlane* out);

/* NOLINTEND(readability-identifier-naming) */
#ifdef __cplusplus
}
#endif

#endif /* STANDEE_STANDEE_H */
