# A plain C program against an installed Standee runtime (docs/engines.md):
#   cmake -S examples/c_orbit -B build-orbit -DCMAKE_PREFIX_PATH=/where/standee/is/installed
#   cmake --build build-orbit && build-orbit/orbit character.stdpkg
# STANDEE_LINK=shared (default: libstandee_runtime.so, the C ABI only) or static (libstandee_runtime.a).
cmake_minimum_required(VERSION 3.16)
project(standee_orbit LANGUAGES C)
find_package(Standee 0.2 REQUIRED)
set(STANDEE_LINK shared CACHE STRING "shared or static")
add_executable(orbit orbit.c)
set_target_properties(orbit PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
if(STANDEE_LINK STREQUAL "static")
  target_link_libraries(orbit PRIVATE Standee::runtime)
else()
  target_link_libraries(orbit PRIVATE Standee::runtime_shared)
endif()
