/* Standee in a window from plain C: load a character package through the C ABI, orbit the camera
 * around it and draw it with the reference renderer (standee_gl.h), as Standee's own programs do.
 *
 *   glfw_orbit PACKAGE.stdpkg                 a window: the camera orbits; drag to turn it, scroll
 *                                             to zoom, space to pause, Esc to quit
 *   glfw_orbit PACKAGE.stdpkg --screenshot AZIMUTH OUT.ppm [--elevation DEG] [--size WxH]
 *                                             one frame offscreen, framed and lit as
 *                                             `standee-cli render --no-ground` frames it
 *   glfw_orbit PACKAGE.stdpkg --bench FRAMES  the cost of a frame over an orbit: the runtime's
 *                                             share (update) and the draw's (GL, to glFinish)
 *
 * MIT licence, like the runtime (LICENSE beside this file). */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
#include <standee/standee.h>

#include "standee_gl.h"

static const double kPi = 3.14159265358979323846;
static const float kSky[3] = {0.55f, 0.68f, 0.82f}; /* standee-cli render's background */

/* ---- A little column-major matrix algebra (what glm's lookAt and perspective compute). ---- */
typedef struct Vec3 {
  double x, y, z;
} Vec3;
static Vec3 sub(Vec3 a, Vec3 b) { return (Vec3){a.x - b.x, a.y - b.y, a.z - b.z}; }
static double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static Vec3 cross(Vec3 a, Vec3 b) {
  return (Vec3){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
static Vec3 normalised(Vec3 a) {
  const double n = sqrt(dot(a, a));
  return (Vec3){a.x / n, a.y / n, a.z / n};
}

static void multiply(const float a[16], const float b[16], float out[16]) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
}

/* Right-handed look-at and a perspective with clip z in [-1, 1]. */
static void lookAt(Vec3 eye, Vec3 target, float out[16]) {
  const Vec3 f = normalised(sub(target, eye));
  const Vec3 s = normalised(cross(f, (Vec3){0, 1, 0}));
  const Vec3 u = cross(s, f);
  const float m[16] = {
      (float)s.x, (float)u.x, (float)-f.x, 0, (float)s.y,          (float)u.y,          (float)-f.y,        0,
      (float)s.z, (float)u.z, (float)-f.z, 0, (float)-dot(s, eye), (float)-dot(u, eye), (float)dot(f, eye), 1};
  memcpy(out, m, sizeof m);
}

static void perspective(double fovYDeg, double aspect, double near, double far, float out[16]) {
  const double f = 1.0 / tan(0.5 * fovYDeg * kPi / 180.0);
  memset(out, 0, 16 * sizeof(float));
  out[0] = (float)(f / aspect);
  out[5] = (float)f;
  out[10] = (float)((far + near) / (near - far));
  out[11] = -1.0f;
  out[14] = (float)(2.0 * far * near / (near - far));
}

/* ---- The character: its instance, its atlas pages on the GPU. ---- */
typedef struct Character {
  StandeeCharacter* character;
  StandeeInstance* instance;
  GLuint* pages;
  int32_t pageCount;
  int32_t pageWidth[64], pageHeight[64];
  float anchorX, anchorY, pixelsPerUnit;
  int32_t canvasWidth, canvasHeight;
} Character;

static int fail(const char* what) {
  fprintf(stderr, "glfw_orbit: %s: %s\n", what, standee_last_error());
  return 0;
}

static int loadCharacter(const char* path, Character* c) {
  memset(c, 0, sizeof *c);
  if (standee_character_load_file(path, &c->character) != STANDEE_OK) return fail(path);
  if (standee_instance_create(c->character, &c->instance) != STANDEE_OK) return fail("standee_instance_create");
  if (standee_character_canvas(c->character, &c->canvasWidth, &c->canvasHeight, &c->anchorX, &c->anchorY,
                               &c->pixelsPerUnit) != STANDEE_OK)
    return fail("standee_character_canvas");
  if (standee_character_atlas_page_count(c->character, &c->pageCount) != STANDEE_OK) return fail("atlas");
  if (c->pageCount > 64) {
    fprintf(stderr, "glfw_orbit: %s has %d atlas pages, this sample draws at most 64\n", path, (int)c->pageCount);
    return 0;
  }
  c->pages = (GLuint*)calloc((size_t)c->pageCount + 1, sizeof(GLuint));
  for (int32_t p = 0; p < c->pageCount; ++p) {
    StandeeImage page;
    if (standee_character_atlas_page(c->character, p, &page) != STANDEE_OK) return fail("standee_character_atlas_page");
    c->pages[p] = standee_gl_create_texture(page.rgba, page.width, page.height);
    c->pageWidth[p] = page.width;
    c->pageHeight[p] = page.height;
  }
  return 1;
}

static void releaseCharacter(Character* c) {
  if (c->pages) glDeleteTextures(c->pageCount, c->pages);
  free(c->pages);
  standee_instance_release(c->instance);
  standee_character_release(c->character);
}

/* Where a part's drawing of a view is: its atlas page and rectangle. */
static StandeeGlTexture drawingTexture(const Character* c, int32_t part, int32_t view, int32_t drawing) {
  StandeeGlTexture texture = {0, 0, 0, 0, 0};
  StandeeAtlasRect rect;
  if (standee_character_frame_atlas_rect(c->character, part, view, drawing, &rect) != STANDEE_OK || rect.page < 0 ||
      rect.page >= c->pageCount)
    return texture;
  texture.id = c->pages[rect.page];
  texture.offset_x = (float)rect.x;
  texture.offset_y = (float)rect.y;
  texture.width = (float)c->pageWidth[rect.page];
  texture.height = (float)c->pageHeight[rect.page];
  return texture;
}

/* The camera of `standee-cli render`: aimed at the middle of the canvas, far enough that the
 * canvas height fills 80 % of the picture at this vertical field of view. */
typedef struct Camera {
  double azimuthDeg, elevationDeg, fovDeg, distance;
  Vec3 target;
} Camera;

static Camera framingCamera(const Character* c, double azimuthDeg, double elevationDeg) {
  Camera camera;
  const double heightM = c->canvasHeight / c->pixelsPerUnit;
  camera.azimuthDeg = azimuthDeg;
  camera.elevationDeg = elevationDeg;
  camera.fovDeg = 30;
  camera.target = (Vec3){0, (c->anchorY - 0.5 * c->canvasHeight) / c->pixelsPerUnit, 0};
  camera.distance = (0.5 * heightM / 0.8) / tan(0.5 * camera.fovDeg * kPi / 180.0);
  return camera;
}

static Vec3 cameraEye(const Camera* camera) {
  const double a = camera->azimuthDeg * kPi / 180.0, e = camera->elevationDeg * kPi / 180.0;
  return (Vec3){camera->target.x - sin(a) * cos(e) * camera->distance, camera->target.y + sin(e) * camera->distance,
                camera->target.z + cos(a) * cos(e) * camera->distance};
}

/* Evaluates the character for the camera: the runtime's share of a frame. */
static int update(Character* c, const Camera* camera) {
  const Vec3 eye = cameraEye(camera);
  /* The camera in the character's frame; elevation is measured from the canvas middle. */
  if (standee_instance_set_camera(c->instance, (float)eye.x, (float)(eye.y - camera->target.y), (float)eye.z) !=
      STANDEE_OK)
    return fail("standee_instance_set_camera");
  if (standee_instance_update(c->instance) != STANDEE_OK) return fail("standee_instance_update");
  return 1;
}

/* Draws the evaluated character: the draw's share. */
static void draw(StandeeGl* gl, const Character* c, const Camera* camera, int width, int height) {
  float view[16], projection[16], viewProjection[16];
  lookAt(cameraEye(camera), camera->target, view);
  perspective(camera->fovDeg, (double)width / height, 0.05, 200.0, projection);
  multiply(projection, view, viewProjection);

  glViewport(0, 0, width, height);
  glClearColor(kSky[0], kSky[1], kSky[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  StandeeGlPlane plane = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, c->anchorX, c->anchorY, c->pixelsPerUnit, 0};
  standee_instance_billboard(c->instance, plane.right, plane.up);
  standee_gl_begin(gl, viewProjection, &plane);
  int32_t parts = 0;
  standee_instance_part_count(c->instance, &parts);
  for (int32_t i = 0; i < parts; ++i) {
    StandeePart part;
    int32_t drawing = 0;
    if (standee_instance_part(c->instance, i, &part) != STANDEE_OK) continue;
    standee_instance_part_drawing(c->instance, i, &drawing);
    /* A part may lean by its own ξ and shift by its own vertical parallax: its own plane. */
    StandeePartPlane own;
    memset(&own, 0, sizeof own);
    own.struct_size = sizeof own;
    if (standee_instance_part_plane(c->instance, i, &own) == STANDEE_OK) {
      memcpy(plane.right, own.right, sizeof plane.right);
      memcpy(plane.up, own.up, sizeof plane.up);
      plane.shift_y_px = own.shift_y_px;
    }
    standee_gl_set_plane(gl, &plane);
    const StandeeGlTexture source = drawingTexture(c, part.part, part.source_view, drawing);
    const StandeeGlTexture target = drawingTexture(c, part.part, part.target_view, drawing);
    standee_gl_draw_part(gl, &part, &source, &target, STANDEE_GL_ALL_LAYERS);
  }
  standee_gl_end(gl);
}

static double seconds(void) {
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  return (double)now.tv_sec + 1e-9 * (double)now.tv_nsec;
}

static int compareDoubles(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

/* An offscreen colour + depth target of the picture's size. */
typedef struct Target {
  GLuint framebuffer, colour, depth;
} Target;

static int makeTarget(Target* t, int width, int height) {
  glGenRenderbuffers(1, &t->colour);
  glBindRenderbuffer(GL_RENDERBUFFER, t->colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glGenRenderbuffers(1, &t->depth);
  glBindRenderbuffer(GL_RENDERBUFFER, t->depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glGenFramebuffers(1, &t->framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, t->framebuffer);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t->colour);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, t->depth);
  return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
}

static int writePpm(const char* path, int width, int height) {
  unsigned char* rgba = (unsigned char*)malloc((size_t)width * (size_t)height * 4);
  if (!rgba) return 0;
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  FILE* file = fopen(path, "wb");
  int ok = file != NULL;
  if (ok) {
    fprintf(file, "P6\n%d %d\n255\n", width, height);
    for (int y = height - 1; y >= 0 && ok; --y) /* GL rows are bottom to top */
      for (int x = 0; x < width && ok; ++x)
        ok = fwrite(rgba + ((size_t)y * (size_t)width + (size_t)x) * 4, 3, 1, file) == 1;
    ok = fclose(file) == 0 && ok;
  }
  free(rgba);
  if (!ok) fprintf(stderr, "glfw_orbit: cannot write %s\n", path);
  return ok;
}

int main(int argc, char** argv) {
  const char* usage =
      "usage: glfw_orbit PACKAGE.stdpkg [--screenshot AZIMUTH OUT.ppm [--elevation DEG] [--size WxH] | --bench "
      "FRAMES]\n";
  if (argc < 2) {
    fputs(usage, stderr);
    return 2;
  }
  const char* screenshot = NULL;
  double azimuth = 0, elevation = 0;
  int width = 512, height = 512, benchFrames = 0;
  for (int i = 2; i < argc; ++i) {
    if (!strcmp(argv[i], "--screenshot") && i + 2 < argc) {
      azimuth = atof(argv[++i]);
      screenshot = argv[++i];
    } else if (!strcmp(argv[i], "--elevation") && i + 1 < argc) {
      elevation = atof(argv[++i]);
    } else if (!strcmp(argv[i], "--size") && i + 1 < argc) {
      if (sscanf(argv[++i], "%dx%d", &width, &height) != 2 || width < 1 || height < 1 || width > 8192 ||
          height > 8192) {
        fputs("glfw_orbit: --size needs WxH (1 to 8192 each)\n", stderr);
        return 2;
      }
    } else if (!strcmp(argv[i], "--bench") && i + 1 < argc) {
      benchFrames = atoi(argv[++i]);
      if (benchFrames < 1 || benchFrames > 100000) {
        fputs("glfw_orbit: --bench needs 1 to 100000 frames\n", stderr);
        return 2;
      }
    } else {
      fputs(usage, stderr);
      return 2;
    }
  }
  if (standee_abi_version() < STANDEE_ABI_VERSION) {
    fprintf(stderr, "glfw_orbit: the Standee library has ABI %d, this program needs %d\n", (int)standee_abi_version(),
            STANDEE_ABI_VERSION);
    return 1;
  }
  const int offscreen = screenshot != NULL || benchFrames > 0;

  if (!glfwInit()) {
    fputs("glfw_orbit: GLFW cannot start (no display? run under xvfb-run when headless)\n", stderr);
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, offscreen ? GLFW_FALSE : GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(offscreen ? 64 : 960, offscreen ? 64 : 720, "Standee: glfw_orbit", NULL, NULL);
  if (!window) {
    fputs("glfw_orbit: no OpenGL 3.3 core context\n", stderr);
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(offscreen ? 0 : 1);

  char error[1024];
  StandeeGl* gl = standee_gl_create(error, sizeof error);
  Character c;
  int status = 0;
  if (!gl) {
    fprintf(stderr, "glfw_orbit: %s\n", error);
    status = 1;
  } else if (!loadCharacter(argv[1], &c)) {
    status = 1;
  } else if (offscreen) {
    Target target = {0, 0, 0};
    if (!makeTarget(&target, width, height)) {
      fprintf(stderr, "glfw_orbit: cannot make a %dx%d render target\n", width, height);
      status = 1;
    } else if (screenshot) {
      const Camera camera = framingCamera(&c, azimuth, elevation);
      status = update(&c, &camera) ? 0 : 1;
      if (status == 0) {
        draw(gl, &c, &camera, width, height);
        glFinish();
        status = writePpm(screenshot, width, height) ? 0 : 1;
      }
      if (status == 0)
        printf("%s: azimuth %.2f deg, elevation %.2f deg, %dx%d\n", screenshot, azimuth, elevation, width, height);
    } else {
      /* The cost of a frame over one orbit at 10 degrees elevation: the runtime's share (update)
       * and the draw's (the GL calls and glFinish, so the GPU's work is in it). */
      double* runtime = (double*)malloc(sizeof(double) * (size_t)benchFrames);
      double* drawing = (double*)malloc(sizeof(double) * (size_t)benchFrames);
      for (int f = 0; f < benchFrames && runtime && drawing; ++f) {
        const Camera camera = framingCamera(&c, -180.0 + 360.0 * f / benchFrames, 10.0);
        const double t0 = seconds();
        if (!update(&c, &camera)) {
          status = 1;
          break;
        }
        const double t1 = seconds();
        draw(gl, &c, &camera, width, height);
        glFinish();
        runtime[f] = (t1 - t0) * 1e3;
        drawing[f] = (seconds() - t1) * 1e3;
      }
      if (status == 0 && runtime && drawing) {
        double runtimeSum = 0, drawSum = 0;
        for (int f = 0; f < benchFrames; ++f) {
          runtimeSum += runtime[f];
          drawSum += drawing[f];
        }
        qsort(runtime, (size_t)benchFrames, sizeof(double), compareDoubles);
        qsort(drawing, (size_t)benchFrames, sizeof(double), compareDoubles);
        printf(
            "frame cost over an orbit of %d frames at %dx%d: runtime mean %.3f ms (median %.3f), draw mean %.3f ms "
            "(median %.3f); the runtime's share %.1f %%\n",
            benchFrames, width, height, runtimeSum / benchFrames, runtime[benchFrames / 2], drawSum / benchFrames,
            drawing[benchFrames / 2], 100.0 * runtimeSum / (runtimeSum + drawSum));
      }
      free(runtime);
      free(drawing);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &target.framebuffer);
    glDeleteRenderbuffers(1, &target.colour);
    glDeleteRenderbuffers(1, &target.depth);
    releaseCharacter(&c);
  } else {
    /* Interactive: the camera orbits at 30 degrees a second; drag turns it, scroll zooms. */
    Camera camera = framingCamera(&c, 0, 10);
    double last = glfwGetTime(), lastX = 0, lastY = 0;
    int paused = 0, spaceWasDown = 0;
    while (!glfwWindowShouldClose(window) && status == 0) {
      glfwPollEvents();
      const double now = glfwGetTime();
      if (glfwGetKey(window, GLFW_KEY_ESCAPE) == GLFW_PRESS) glfwSetWindowShouldClose(window, GLFW_TRUE);
      const int spaceDown = glfwGetKey(window, GLFW_KEY_SPACE) == GLFW_PRESS;
      if (spaceDown && !spaceWasDown) paused = !paused;
      spaceWasDown = spaceDown;
      double x, y;
      glfwGetCursorPos(window, &x, &y);
      if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
        camera.azimuthDeg -= (x - lastX) * 0.4;
        camera.elevationDeg = fmin(80.0, fmax(-60.0, camera.elevationDeg + (y - lastY) * 0.3));
      } else if (!paused) {
        camera.azimuthDeg += 30.0 * (now - last);
      }
      lastX = x;
      lastY = y;
      last = now;
      int w, h;
      glfwGetFramebufferSize(window, &w, &h);
      if (w > 0 && h > 0 && update(&c, &camera)) draw(gl, &c, &camera, w, h);
      glfwSwapBuffers(window);
    }
    releaseCharacter(&c);
  }
  standee_gl_destroy(gl);
  glfwDestroyWindow(window);
  glfwTerminate();
  return status;
}
