/* Standee's reference renderer (standee_gl.h). MIT licence: LICENSE beside this file. */
#include "standee_gl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef STANDEE_GL_INCLUDE
#include STANDEE_GL_INCLUDE
#else
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
#endif

/* The vertex shader places the part's canvas pixels on the character's plane (standee_gl.h,
 * StandeeGlPlane) and turns the pixel UVs into texture coordinates of the two drawings. */
static const char* const kVertexShader =
    "#version 330 core\n"
    "layout(location = 0) in vec2 inCanvas;\n"   /* StandeeVertex x, y: canvas pixels, y down */
    "layout(location = 1) in vec2 inUvSource;\n" /* u0, v0: pixels in the source drawing */
    "layout(location = 2) in vec2 inUvTarget;\n" /* u1, v1: pixels in the target drawing */
    "layout(location = 3) in float inCut;\n"     /* m: the margin coordinate */
    "uniform mat4 uViewProjection;\n"
    "uniform vec3 uOrigin;\n"
    "uniform vec3 uRight;\n"
    "uniform vec3 uUp;\n"
    "uniform vec2 uAnchor;\n"
    "uniform float uUnitsPerPixel;\n"
    "uniform float uParallax;\n"
    "uniform float uShiftY;\n"
    "uniform vec4 uSourceRect;\n" /* the drawing's offset in its texture (xy) and the texture's size (zw) */
    "uniform vec4 uTargetRect;\n"
    "out vec2 vUvSource;\n"
    "out vec2 vUvTarget;\n"
    "out float vCut;\n"
    "void main() {\n"
    "  vUvSource = (inUvSource + uSourceRect.xy) / uSourceRect.zw;\n"
    "  vUvTarget = (inUvTarget + uTargetRect.xy) / uTargetRect.zw;\n"
    "  vCut = inCut;\n"
    "  float x = (inCanvas.x + uParallax - uAnchor.x) * uUnitsPerPixel;\n"
    "  float y = (uAnchor.y - (inCanvas.y + uShiftY)) * uUnitsPerPixel;\n"
    "  gl_Position = uViewProjection * vec4(uOrigin + uRight * x + uUp * y, 1.0);\n"
    "}\n";

/* Cross-dissolve of the two drawings riding on the morph, the per-fragment margin cut, and
 * premultiplied output (blend ONE, ONE_MINUS_SRC_ALPHA). */
static const char* const kFragmentShader =
    "#version 330 core\n"
    "in vec2 vUvSource;\n"
    "in vec2 vUvTarget;\n"
    "in float vCut;\n"
    "uniform sampler2D uSource;\n"
    "uniform sampler2D uTarget;\n"
    "uniform int uMode;\n" /* 0 morph (both, blended), 1 source only, 2 target only, 3 distortion k (in vCut) */
    "uniform float uBlend;\n"
    "uniform float uOpacity;\n"
    "uniform float uCutThreshold;\n"
    "out vec4 outColour;\n"
    "vec4 premultiplied(vec4 texel) { return vec4(texel.rgb * texel.a, texel.a); }\n"
    /* k = 0 green, 0.25 yellow, >= 0.5 red; a flipped triangle (k huge) magenta. */
    "vec3 heat(float k) {\n"
    "  if (k > 1e8) return vec3(1.0, 0.0, 1.0);\n"
    "  float s = clamp(k / 0.5, 0.0, 1.0);\n"
    "  return s < 0.5 ? mix(vec3(0.1, 0.8, 0.2), vec3(1.0, 0.9, 0.1), s * 2.0)\n"
    "                 : mix(vec3(1.0, 0.9, 0.1), vec3(0.9, 0.1, 0.1), s * 2.0 - 1.0);\n"
    "}\n"
    "void main() {\n"
    "  if (uMode == 3) {\n"
    "    outColour = vec4(heat(vCut), 1.0) * uOpacity;\n"
    "    return;\n"
    "  }\n"
    "  if (vCut > uCutThreshold) discard;\n"
    "  vec4 colour;\n"
    "  if (uMode == 1) {\n"
    "    colour = premultiplied(texture(uSource, vUvSource));\n"
    "  } else if (uMode == 2) {\n"
    "    colour = premultiplied(texture(uTarget, vUvTarget));\n"
    "  } else {\n"
    "    colour = mix(premultiplied(texture(uSource, vUvSource)), premultiplied(texture(uTarget, vUvTarget)), "
    "uBlend);\n"
    "  }\n"
    "  colour *= uOpacity;\n"
    "  if (colour.a <= 0.0) discard;\n"
    "  outColour = colour;\n"
    "}\n";

enum { kModeMorph = 0, kModeSource = 1, kModeTarget = 2, kModeDistortion = 3 };

/* Vertices and indices stream through one buffer each: every part is written past the last with
 * an unsynchronised map, and a full buffer is orphaned (given fresh storage), so nothing a queued
 * draw still reads is ever rewritten. Rewriting such storage makes a tiling rasteriser (Mesa's
 * llvmpipe, mobile GPUs) finish everything queued first: one buffer refilled per part did that
 * once per part, most of a character's cost on llvmpipe (app/README.md, "Measured"). */
typedef struct {
  GLenum target;
  size_t capacity, used; /* bytes */
} StreamBuffer;

enum { kFirstStreamBytes = 1 << 20 };

struct StandeeGl {
  GLuint program, vao, vbo, ebo;
  StreamBuffer vertexStream, indexStream;
  GLint viewProjection, origin, right, up, anchor, unitsPerPixel, parallax, shiftY, sourceRect, targetRect;
  GLint mode, blend, opacity, cutThreshold;
  StandeeVertex* distortion; /* the distortion view's triangles, grown as needed */
  size_t distortionCapacity;
};

static void setError(char* error, size_t size, const char* what, const char* log) {
  if (error && size > 0) snprintf(error, size, "%s%s", what, log);
}

static GLuint compileShader(GLenum type, const char* source, const char* name, char* error, size_t errorSize) {
  const GLuint shader = glCreateShader(type);
  GLint ok = 0;
  glShaderSource(shader, 1, &source, NULL);
  glCompileShader(shader);
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {0};
    glGetShaderInfoLog(shader, sizeof log, NULL, log);
    setError(error, errorSize, name, log);
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

StandeeGl* standee_gl_create(char* error, size_t error_size) {
  const GLuint vs =
      compileShader(GL_VERTEX_SHADER, kVertexShader, "Standee's vertex shader does not compile: ", error, error_size);
  if (!vs) return NULL;
  const GLuint fs = compileShader(GL_FRAGMENT_SHADER, kFragmentShader,
                                  "Standee's fragment shader does not compile: ", error, error_size);
  if (!fs) {
    glDeleteShader(vs);
    return NULL;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) {
    char log[1024] = {0};
    glGetProgramInfoLog(program, sizeof log, NULL, log);
    setError(error, error_size, "Standee's shaders do not link: ", log);
    glDeleteProgram(program);
    return NULL;
  }
  StandeeGl* gl = (StandeeGl*)calloc(1, sizeof *gl);
  if (!gl) {
    setError(error, error_size, "out of memory", "");
    glDeleteProgram(program);
    return NULL;
  }
  gl->program = program;
  gl->vertexStream.target = GL_ARRAY_BUFFER;
  gl->indexStream.target = GL_ELEMENT_ARRAY_BUFFER;
  gl->viewProjection = glGetUniformLocation(program, "uViewProjection");
  gl->origin = glGetUniformLocation(program, "uOrigin");
  gl->right = glGetUniformLocation(program, "uRight");
  gl->up = glGetUniformLocation(program, "uUp");
  gl->anchor = glGetUniformLocation(program, "uAnchor");
  gl->unitsPerPixel = glGetUniformLocation(program, "uUnitsPerPixel");
  gl->parallax = glGetUniformLocation(program, "uParallax");
  gl->shiftY = glGetUniformLocation(program, "uShiftY");
  gl->sourceRect = glGetUniformLocation(program, "uSourceRect");
  gl->targetRect = glGetUniformLocation(program, "uTargetRect");
  gl->mode = glGetUniformLocation(program, "uMode");
  gl->blend = glGetUniformLocation(program, "uBlend");
  gl->opacity = glGetUniformLocation(program, "uOpacity");
  gl->cutThreshold = glGetUniformLocation(program, "uCutThreshold");
  glUseProgram(program);
  glUniform1i(glGetUniformLocation(program, "uSource"), 0);
  glUniform1i(glGetUniformLocation(program, "uTarget"), 1);
  glUseProgram(0);

  /* One vertex array: StandeeVertex as it comes from the runtime, 7 floats. */
  glGenVertexArrays(1, &gl->vao);
  glGenBuffers(1, &gl->vbo);
  glGenBuffers(1, &gl->ebo);
  glBindVertexArray(gl->vao);
  glBindBuffer(GL_ARRAY_BUFFER, gl->vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gl->ebo);
  const GLsizei stride = (GLsizei)sizeof(StandeeVertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, (const void*)offsetof(StandeeVertex, x));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, (const void*)offsetof(StandeeVertex, u0));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, (const void*)offsetof(StandeeVertex, u1));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, stride, (const void*)offsetof(StandeeVertex, m));
  glBindVertexArray(0);
  return gl;
}

void standee_gl_destroy(StandeeGl* gl) {
  if (!gl) return;
  glDeleteProgram(gl->program);
  glDeleteBuffers(1, &gl->vbo);
  glDeleteBuffers(1, &gl->ebo);
  glDeleteVertexArrays(1, &gl->vao);
  free(gl->distortion);
  free(gl);
}

uint32_t standee_gl_create_texture(const uint8_t* rgba, int32_t width, int32_t height) {
  GLuint id = 0;
  if (!rgba || width <= 0 || height <= 0) return 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return id;
}

void standee_gl_set_plane(StandeeGl* gl, const StandeeGlPlane* plane) {
  glUniform3fv(gl->origin, 1, plane->origin);
  glUniform3fv(gl->right, 1, plane->right);
  glUniform3fv(gl->up, 1, plane->up);
  glUniform2f(gl->anchor, plane->anchor_x, plane->anchor_y);
  glUniform1f(gl->unitsPerPixel, plane->pixels_per_unit > 0 ? 1.0f / plane->pixels_per_unit : 0.0f);
  glUniform1f(gl->shiftY, plane->shift_y_px);
}

void standee_gl_begin(StandeeGl* gl, const float view_projection[16], const StandeeGlPlane* plane) {
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);   /* parts share one plane: order, not depth, decides among them */
  glDisable(GL_CULL_FACE); /* the plane may be seen from behind while the camera crosses it */
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA); /* premultiplied, as the fragment shader writes */
  glUseProgram(gl->program);
  glUniformMatrix4fv(gl->viewProjection, 1, GL_FALSE, view_projection);
  standee_gl_set_plane(gl, plane);
  glBindVertexArray(gl->vao);
  glBindBuffer(GL_ARRAY_BUFFER, gl->vbo);
}

/* Copies `bytes` into the stream bound to its target, at an offset that is a multiple of `align`;
 * returns that offset. */
static size_t streamWrite(StreamBuffer* stream, const void* data, size_t bytes, size_t align) {
  size_t offset = (stream->used + align - 1) / align * align;
  if (offset + bytes > stream->capacity) {
    size_t capacity = stream->capacity ? stream->capacity : (size_t)kFirstStreamBytes;
    while (capacity < bytes) capacity *= 2;
    glBufferData(stream->target, (GLsizeiptr)capacity, NULL, GL_STREAM_DRAW);
    stream->capacity = capacity;
    offset = 0;
  }
  void* mapped = glMapBufferRange(stream->target, (GLintptr)offset, (GLsizeiptr)bytes,
                                  GL_MAP_WRITE_BIT | GL_MAP_UNSYNCHRONIZED_BIT | GL_MAP_INVALIDATE_RANGE_BIT);
  if (mapped) {
    memcpy(mapped, data, bytes);
    glUnmapBuffer(stream->target);
  } else {
    glBufferSubData(stream->target, (GLintptr)offset, (GLsizeiptr)bytes, data); /* correct, if slower */
  }
  stream->used = offset + bytes;
  return offset;
}

static int hasDrawing(const StandeeGlTexture* texture) {
  return texture && texture->id != 0 && texture->width > 0 && texture->height > 0;
}

static void bindDrawing(GLenum unit, GLint rect, const StandeeGlTexture* texture) {
  const int present = hasDrawing(texture);
  glActiveTexture(unit);
  glBindTexture(GL_TEXTURE_2D, present ? texture->id : 0);
  if (present) {
    glUniform4f(rect, texture->offset_x, texture->offset_y, texture->width, texture->height);
  } else {
    glUniform4f(rect, 0.0f, 0.0f, 1.0f, 1.0f);
  }
}

/* A layer is drawn when it is visible (indices, opacity and a cut threshold above 0) and its
 * index range lies inside the part's indices. */
static int drawable(const StandeePart* part, const StandeeLayer* layer) {
  return layer->index_count > 0 && layer->opacity > 0 && layer->cut_threshold > 0 && layer->first_index >= 0 &&
         layer->first_index <= part->index_count - layer->index_count;
}

void standee_gl_draw_part(StandeeGl* gl, const StandeePart* part, const StandeeGlTexture* source,
                          const StandeeGlTexture* target, uint32_t layer_mask) {
  if (!part || part->vertex_count <= 0 || part->index_count <= 0) return;
  const size_t vertexOffset = streamWrite(&gl->vertexStream, part->vertices,
                                          (size_t)part->vertex_count * sizeof(StandeeVertex), sizeof(StandeeVertex));
  const size_t indexOffset =
      streamWrite(&gl->indexStream, part->indices, (size_t)part->index_count * sizeof(uint32_t), sizeof(uint32_t));
  const GLint baseVertex = (GLint)(vertexOffset / sizeof(StandeeVertex));
  glUniform1f(gl->parallax, part->parallax_px);
  bindDrawing(GL_TEXTURE0, gl->sourceRect, source);
  bindDrawing(GL_TEXTURE1, gl->targetRect, target);
  const int haveSource = hasDrawing(source), haveTarget = hasDrawing(target);
  for (int32_t i = 0; i < part->layer_count; ++i) {
    const StandeeLayer* layer = &part->layers[i];
    const int32_t kind = layer->kind;
    if (kind < 0 || kind > STANDEE_LAYER_TARGET_DRAWING || !(layer_mask & STANDEE_GL_LAYER_BIT(kind))) continue;
    if (!drawable(part, layer)) continue;
    const int usesSource = kind != STANDEE_LAYER_TARGET_MARGIN && kind != STANDEE_LAYER_TARGET_DRAWING;
    const int usesTarget = kind != STANDEE_LAYER_SOURCE_MARGIN && kind != STANDEE_LAYER_SOURCE_DRAWING;
    if (kind != STANDEE_LAYER_MORPH && ((usesSource && !haveSource) || (usesTarget && !haveTarget))) continue;
    glUniform1i(gl->mode, kind == STANDEE_LAYER_MORPH ? kModeMorph : usesSource ? kModeSource : kModeTarget);
    glUniform1f(gl->blend, layer->blend);
    glUniform1f(gl->opacity, layer->opacity);
    glUniform1f(gl->cutThreshold, layer->cut_threshold);
    glDrawElementsBaseVertex(GL_TRIANGLES, layer->index_count, GL_UNSIGNED_INT,
                             (const void*)(indexOffset + (size_t)layer->first_index * sizeof(uint32_t)), baseVertex);
  }
}

/* Conformal distortion k = |f_zbar| / |f_z| of the affine map of a triangle from its rest shape
 * (its source-drawing UVs) to its position now; a huge value when it is flipped. */
static float triangleDistortion(const StandeeVertex* a, const StandeeVertex* b, const StandeeVertex* c) {
  const double e11 = b->u0 - a->u0, e12 = c->u0 - a->u0, e21 = b->v0 - a->v0, e22 = c->v0 - a->v0;
  const double d11 = b->x - a->x, d12 = c->x - a->x, d21 = b->y - a->y, d22 = c->y - a->y;
  const double det = e11 * e22 - e12 * e21;
  if (fabs(det) < 1e-12) return 0.0f;
  /* J = D E^-1 */
  const double i11 = e22 / det, i12 = -e12 / det, i21 = -e21 / det, i22 = e11 / det;
  const double ja = d11 * i11 + d12 * i21, jb = d11 * i12 + d12 * i22;
  const double jc = d21 * i11 + d22 * i21, jd = d21 * i12 + d22 * i22;
  if (ja * jd - jb * jc <= 0) return 1e9f;
  return (float)(hypot(ja - jd, jc + jb) / hypot(ja + jd, jc - jb));
}

void standee_gl_draw_distortion(StandeeGl* gl, const StandeePart* part, float opacity) {
  if (!part || part->vertex_count <= 0) return;
  size_t count = 0;
  for (int32_t l = 0; l < part->layer_count; ++l) {
    const StandeeLayer* layer = &part->layers[l];
    if (layer->kind == STANDEE_LAYER_MORPH && drawable(part, layer)) count += (size_t)layer->index_count / 3 * 3;
  }
  if (count == 0) return;
  if (count > gl->distortionCapacity) {
    StandeeVertex* grown = (StandeeVertex*)realloc(gl->distortion, count * sizeof(StandeeVertex));
    if (!grown) return;
    gl->distortion = grown;
    gl->distortionCapacity = count;
  }
  size_t next = 0;
  for (int32_t l = 0; l < part->layer_count; ++l) {
    const StandeeLayer* layer = &part->layers[l];
    if (layer->kind != STANDEE_LAYER_MORPH || !drawable(part, layer)) continue;
    for (int32_t i = layer->first_index; i + 2 < layer->first_index + layer->index_count; i += 3) {
      const uint32_t* t = &part->indices[i];
      if (t[0] >= (uint32_t)part->vertex_count || t[1] >= (uint32_t)part->vertex_count ||
          t[2] >= (uint32_t)part->vertex_count)
        continue;
      const float k = triangleDistortion(&part->vertices[t[0]], &part->vertices[t[1]], &part->vertices[t[2]]);
      for (int corner = 0; corner < 3; ++corner) {
        StandeeVertex v = part->vertices[t[corner]];
        v.m = k;
        gl->distortion[next++] = v;
      }
    }
  }
  const size_t offset =
      streamWrite(&gl->vertexStream, gl->distortion, next * sizeof(StandeeVertex), sizeof(StandeeVertex));
  glUniform1f(gl->parallax, part->parallax_px);
  glUniform1i(gl->mode, kModeDistortion);
  glUniform1f(gl->opacity, opacity);
  glDrawArrays(GL_TRIANGLES, (GLint)(offset / sizeof(StandeeVertex)), (GLsizei)next);
}

void standee_gl_end(StandeeGl* gl) {
  (void)gl;
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
  glUseProgram(0);
}
