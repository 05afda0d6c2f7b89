cmake_minimum_required(VERSION 3.22)
# The version is written once, in the C ABI header (STANDEE_VERSION_MAJOR ... and STANDEE_ABI_VERSION).
file(STRINGS core/runtime/include/standee/standee.h standee_version_lines
     REGEX "^#define STANDEE_(VERSION_MAJOR|VERSION_MINOR|VERSION_PATCH|ABI_VERSION) [0-9]+")
foreach(line IN LISTS standee_version_lines)
  string(REGEX MATCH "STANDEE_([A-Z_]+) ([0-9]+)" matched "${line}")
  set(STANDEE_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
project(Standee VERSION ${STANDEE_VERSION_MAJOR}.${STANDEE_VERSION_MINOR}.${STANDEE_VERSION_PATCH} LANGUAGES C CXX)

# Standee: eight-view 2D characters that stand in 3D/VR scenes.
# Targets, one way only:  standee_runtime <- standee_authoring <- standee_render/standee_ui <- app.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Only the runtime (what engines link): a C++ compiler, Eigen, nlohmann_json and stb; CGAL, Boost,
# GL, GLFW and ImGui are not looked for. docs/engines.md.
option(STANDEE_RUNTIME_ONLY "Build only the runtime library (no authoring, editor, tools or tests)" OFF)
option(STANDEE_RUNTIME_SHARED "Also build the runtime as a shared library that exports the C ABI only"
       ${BUILD_SHARED_LIBS})
# A project that vendors Standee keeps its own warning policy: -Werror only when we are the top.
option(STANDEE_STRICT "Treat warnings as errors" ${PROJECT_IS_TOP_LEVEL})
option(STANDEE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(STANDEE_RUNTIME_ONLY)
  set(STANDEE_BUILD_GUI OFF)
  set(STANDEE_BUILD_TESTS OFF)
  set(STANDEE_BUILD_BENCHMARKS OFF)
endif()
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
if(PROJECT_IS_TOP_LEVEL AND NOT STANDEE_FULL_DEBUG_INFO)
  foreach(lang C CXX)
    string(REGEX REPLACE "(^| )-g( |$)" "\\1-g1\\2" CMAKE_${lang}_FLAGS_RELWITHDEBINFO "${CMAKE_${lang}_FLAGS_RELWITHDEBINFO}")
  endforeach()
endif()

find_program(CCACHE_PROGRAM ccache)
if(PROJECT_IS_TOP_LEVEL AND CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(StandeeOptions)
include(StandeeDependencies)

add_subdirectory(core/runtime)
if(NOT STANDEE_RUNTIME_ONLY)
  add_subdirectory(core/authoring)
  if(STANDEE_BUILD_GUI)
    add_subdirectory(ui)
  endif()
  add_subdirectory(app)
endif()

if(STANDEE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STANDEE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
