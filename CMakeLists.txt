cmake_minimum_required(VERSION 3.22)
project(Standee VERSION 0.1.0 LANGUAGES C CXX)

# Standee: eight-view 2D characters that stand in 3D/VR scenes.
# Targets, one way only:  standee_runtime <- standee_authoring <- standee_render/standee_ui <- app.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(STANDEE_STRICT "Treat warnings as errors" ON)
option(STANDEE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STANDEE_BUILD_GUI "Build the editor, viewer and renderer (needs GLFW, OpenGL, ImGui)" ON)
option(STANDEE_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(STANDEE_TSAN "Build with ThreadSanitizer (scripts/test.sh runs the instance threads test with it)" OFF)
option(STANDEE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan + UBSan)" OFF)
if(STANDEE_SANITIZE)
  set(STANDEE_BENCHMARKS_DEFAULT OFF)
else()
  set(STANDEE_BENCHMARKS_DEFAULT ON)
endif()
option(STANDEE_BUILD_BENCHMARKS "Build the Google Benchmark programs (with the tests)" ${STANDEE_BENCHMARKS_DEFAULT})

# RelWithDebInfo keeps line tables only (-g1): stack traces, sanitizer reports, valgrind and
# perf still name functions, files and lines, and the build is a third faster with objects a
# seventh the size. STANDEE_FULL_DEBUG_INFO=ON restores -g (variables and types, for a debugger).
option(STANDEE_FULL_DEBUG_INFO "Full debug information (-g) in RelWithDebInfo builds" OFF)
if(NOT STANDEE_FULL_DEBUG_INFO)
  foreach(lang C CXX)
    string(REGEX REPLACE "(^| )-g( |$)" "\\1-g1\\2" CMAKE_${lang}_FLAGS_RELWITHDEBINFO "${CMAKE_${lang}_FLAGS_RELWITHDEBINFO}")
  endforeach()
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(StandeeOptions)
include(StandeeDependencies)

add_subdirectory(core/runtime)
add_subdirectory(core/authoring)
if(STANDEE_BUILD_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(STANDEE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STANDEE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
