# A C program that draws a character in a GLFW window with the reference renderer, against an
# installed Standee (docs/engines.md):
#   cmake -S examples/c_glfw -B build-glfw -DCMAKE_PREFIX_PATH=/where/standee/is/installed
#   cmake --build build-glfw && build-glfw/glfw_orbit character.stdpkg
# STANDEE_LINK=shared (default: libstandee_runtime.so) or static (libstandee_runtime.a).
cmake_minimum_required(VERSION 3.16)
project(standee_glfw_orbit LANGUAGES C)
find_package(Standee 0.2 REQUIRED)
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
set(STANDEE_LINK shared CACHE STRING "shared or static")
# The reference renderer is installed as sources: compile it into the program.
add_executable(glfw_orbit glfw_orbit.c ${STANDEE_REFERENCE_GL_DIR}/standee_gl.c)
target_include_directories(glfw_orbit PRIVATE ${STANDEE_REFERENCE_GL_DIR})
set_target_properties(glfw_orbit PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
if(STANDEE_LINK STREQUAL "static")
  target_link_libraries(glfw_orbit PRIVATE Standee::runtime)
else()
  target_link_libraries(glfw_orbit PRIVATE Standee::runtime_shared)
endif()
target_link_libraries(glfw_orbit PRIVATE glfw OpenGL::GL m)
