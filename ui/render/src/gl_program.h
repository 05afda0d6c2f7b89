// Compiling and linking a GLSL program, for every renderer here (scene, environment, overlay).
#pragma once

#include <string>

#include "standee/render/gl.h"
#include "standee/runtime/expected.h"

namespace standee::render::gl_program {

inline Expected<unsigned> compile(GLenum type, const char* source, const char* name) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    return Error{name, "shader", std::string("does not compile: ") + log};
  }
  return shader;
}

inline Expected<unsigned> link(const char* vertex, const char* fragment, const char* name) {
  auto vs = compile(GL_VERTEX_SHADER, vertex, name);
  if (!vs) return vs.error();
  auto fs = compile(GL_FRAGMENT_SHADER, fragment, name);
  if (!fs) {
    glDeleteShader(*vs);
    return fs.error();
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, *vs);
  glAttachShader(program, *fs);
  glLinkProgram(program);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    return Error{name, "shader", std::string("does not link: ") + log};
  }
  return program;
}

}  // namespace standee::render::gl_program
