// OpenGL 3.3 core entry points. libGL (glvnd) exports every core function, so we use the
// prototypes directly instead of a loader.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
