/* Standee's reference renderer: the shaders and the OpenGL 3.3 core draw routine that show a
 * character's draw data (standee/standee.h) as Standee's own editor, viewer and `standee-cli
 * render` show it. They use this code too: it is the only copy. Plain C99, MIT licence (LICENSE
 * beside this file); README.md explains every attribute and rule for a port to another API.
 *
 * Frame loop (a current GL 3.3 core context; standee_instance_update done):
 *   standee_gl_begin(gl, view_projection, &plane);          // plane: standee_instance_billboard
 *   for each part i in order: standee_instance_part(instance, i, &part);
 *                             standee_instance_part_billboard(instance, i, plane.right, plane.up);
 *                             standee_gl_set_plane(gl, &plane);
 *                             standee_gl_draw_part(gl, &part, &source, &target, STANDEE_GL_ALL_LAYERS);
 *   standee_gl_end(gl);
 *
 * GL entry points: by default <GL/gl.h> and <GL/glext.h> with GL_GLEXT_PROTOTYPES (Linux, Mesa,
 * glvnd). Compile standee_gl.c with -DSTANDEE_GL_INCLUDE='"your_loader.h"' to use a loader. */
#ifndef STANDEE_GL_H
#define STANDEE_GL_H

#include <stddef.h>
#include <stdint.h>

#include "standee/standee.h"

#ifdef __cplusplus
extern "C" {
#endif
/* C naming, as standee.h. NOLINTBEGIN(readability-identifier-naming) */

typedef struct StandeeGl StandeeGl;

/* Compiles and links the shaders and creates the vertex arrays. NULL on failure, with the GL
 * compiler's message in `error` (if not NULL; at most error_size bytes, terminated). */
StandeeGl* standee_gl_create(char* error, size_t error_size);
/* Deletes what standee_gl_create made; the context that made it must be current. NULL is fine. */
void standee_gl_destroy(StandeeGl* gl);

/* Where one part's canvas lies in the world this frame: a canvas point (x, y) (pixels, y down) of
 * a part whose layer is shifted by parallax_px lands at
 *   origin + right * (x + parallax_px - anchor_x) / pixels_per_unit
 *          + up * (anchor_y - (y + shift_y_px)) / pixels_per_unit.
 * right, up and shift_y_px come from standee_instance_part_plane (ABI 6: each part leans by its
 * own ξ and shifts by its own vertical parallax; with ABI 5, standee_instance_part_billboard and
 * shift_y_px 0); anchor and pixels_per_unit from standee_character_canvas; origin is where the
 * character stands (world units). */
typedef struct StandeeGlPlane {
  float origin[3];
  float right[3];
  float up[3];
  float anchor_x, anchor_y;
  float pixels_per_unit;
  float shift_y_px;
} StandeeGlPlane;

/* A drawing on a GL texture: the texture's name, where the drawing's top-left pixel is in it
 * (an atlas rectangle's x and y; 0, 0 for a texture that holds one drawing) and the texture's
 * size in pixels. Texture rows are uploaded top row first, as standee_character_drawing gives
 * them (so a UV's v grows downward, like the canvas). id 0: no drawing. */
typedef struct StandeeGlTexture {
  uint32_t id;
  float offset_x, offset_y;
  float width, height;
} StandeeGlTexture;

/* An RGBA8 texture from straight-alpha pixels (standee_character_drawing / _atlas_page), linear
 * filtering, clamped at the edges. Returns the texture name (0 if GL could not make one). */
uint32_t standee_gl_create_texture(const uint8_t* rgba, int32_t width, int32_t height);

/* Binds the program and sets the state the draw data needs: depth test on with depth writes off
 * (the parts share one plane, so their order decides), premultiplied blending (ONE,
 * ONE_MINUS_SRC_ALPHA). view_projection: column-major 4x4, clip = M * world. */
void standee_gl_begin(StandeeGl* gl, const float view_projection[16], const StandeeGlPlane* plane);
/* Moves the character's plane (several characters between one begin and end). */
void standee_gl_set_plane(StandeeGl* gl, const StandeeGlPlane* plane);

/* Which layer kinds standee_gl_draw_part draws: a bit per StandeeLayerKind. */
#define STANDEE_GL_LAYER_BIT(kind) (1u << (kind))
#define STANDEE_GL_ALL_LAYERS 0x1Fu
#define STANDEE_GL_NO_MARGINS 0x19u /* the morph and the two whole drawings: the joint parts alone */

/* Uploads one part's draw data and draws its layers in their order. source and target hold the
 * drawings its UVs refer to (the part's source_view and target_view; with clips, the drawing
 * standee_instance_part_drawing names). A margin or drawing layer whose drawing is missing is
 * skipped; a morph layer draws with what there is. Call for the parts in their order (back to
 * front). */
void standee_gl_draw_part(StandeeGl* gl, const StandeePart* part, const StandeeGlTexture* source,
                          const StandeeGlTexture* target, uint32_t layer_mask);

/* An authoring aid: the part's morph layers again, each triangle flat-coloured by its conformal
 * distortion k against its rest shape in the source drawing (green 0, yellow 0.25, red >= 0.5,
 * magenta flipped), at `opacity`. */
void standee_gl_draw_distortion(StandeeGl* gl, const StandeePart* part, float opacity);

/* Restores depth writes and unbinds the vertex array and textures. */
void standee_gl_end(StandeeGl* gl);

/* NOLINTEND(readability-identifier-naming) */
#ifdef __cplusplus
}
#endif

#endif /* STANDEE_GL_H */
