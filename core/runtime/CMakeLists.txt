# standee_runtime: what engines link. MIT-licensed (LICENSE beside this file).
# May use Eigen, nlohmann_json and stb_image only: no CGAL, no GL, no ImGui (tests/arch checks).
#
# Two libraries from the same sources (docs/engines.md):
#   standee_runtime         static; what in-tree code links (C++ API and C ABI); installed as
#                           Standee::runtime.
#   standee_runtime_shared  with STANDEE_RUNTIME_SHARED (or BUILD_SHARED_LIBS): libstandee_runtime.so,
#                           exporting the C ABI only; installed as Standee::runtime_shared.
set(STANDEE_RUNTIME_SOURCES
  src/animation.cpp
  src/atlas.cpp
  src/c_api.cpp
  src/build_inputs.cpp
  src/character.cpp
  src/deflate.cpp
  src/draw_data.cpp
  src/expected.cpp
  src/file_io.cpp
  src/frame.cpp
  src/image.cpp
  src/mesh2.cpp
  src/package.cpp
  src/project.cpp
  src/json_reader.cpp
  src/project_json.cpp
  src/shape_interpolation.cpp
  src/stb_png.cpp
  src/transition.cpp
  src/transition_io.cpp
  src/views.cpp)
# stb's implementation is third-party code: build it with Debian's headers, without our warnings.
set_source_files_properties(src/stb_png.cpp PROPERTIES COMPILE_OPTIONS "-w")

# One set of objects serves both libraries: position-independent, and compiled with hidden
# visibility, so only the C ABI's functions (STANDEE_API) can leave a shared object, ours or an
# engine plugin that links the static library.
add_library(standee_runtime_objects OBJECT ${STANDEE_RUNTIME_SOURCES})
set_target_properties(standee_runtime_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(standee_runtime_objects SYSTEM PRIVATE ${STB_INCLUDE_DIRS})
target_compile_definitions(standee_runtime_objects PRIVATE STANDEE_BUILDING_SHARED)

function(standee_runtime_library name kind)
  add_library(${name} ${kind} $<TARGET_OBJECTS:standee_runtime_objects>)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Eigen and nlohmann_json are header-only and needed by the C++ headers, which are not
  # installed: an installed consumer (the C ABI) needs neither.
  target_link_libraries(${name}
    PUBLIC $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
    PRIVATE $<BUILD_INTERFACE:standee_options>)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME standee_runtime)
endfunction()

include(GNUInstallDirs)
# The objects' compile requirements are the libraries' (include folders, Eigen, our options).
target_include_directories(standee_runtime_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(standee_runtime_objects PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE standee_options)
standee_runtime_library(standee_runtime STATIC)
# A C program linking the static library links the C++ standard library too.
target_link_libraries(standee_runtime INTERFACE $<INSTALL_INTERFACE:stdc++> $<INSTALL_INTERFACE:m>)
set_target_properties(standee_runtime PROPERTIES EXPORT_NAME runtime)
if(WIN32)  # the shared library's import library is standee_runtime.lib
  set_target_properties(standee_runtime PROPERTIES OUTPUT_NAME standee_runtime_static)
endif()
set(standee_installed standee_runtime)

if(STANDEE_RUNTIME_SHARED)
  standee_runtime_library(standee_runtime_shared SHARED)
  # The version script hides whatever else the linker would export (template instantiations, the
  # C++ runtime's weak symbols). SONAME libstandee_runtime.so.1: the ABI grows compatibly
  # (standee.h, "ABI policy"); the file's version says which ABI it has.
  set_target_properties(standee_runtime_shared PROPERTIES
    EXPORT_NAME runtime_shared
    VERSION 1.${STANDEE_ABI_VERSION}.0 SOVERSION 1
    LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/standee_runtime.map)
  target_compile_definitions(standee_runtime_shared INTERFACE STANDEE_USING_SHARED)
  target_link_options(standee_runtime_shared PRIVATE
    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/standee_runtime.map" "LINKER:--no-undefined")
  list(APPEND standee_installed standee_runtime_shared)
endif()

# Install: the libraries, the C ABI header, a CMake package (find_package(Standee)) and a
# pkg-config file (standee-runtime.pc).
include(CMakePackageConfigHelpers)
install(TARGETS ${standee_installed} EXPORT StandeeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/standee/standee.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/standee)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/standee-runtime)
# The reference renderer's sources (MIT, ui/render/reference): an engine compiles or ports them;
# installed as files, so the runtime's install needs no GL.
set(standee_reference_gl_dir ${CMAKE_INSTALL_DATADIR}/standee/reference_gl)
set(standee_reference_gl_source ${CMAKE_CURRENT_SOURCE_DIR}/../../ui/render/reference)
install(FILES ${standee_reference_gl_source}/standee_gl.h ${standee_reference_gl_source}/standee_gl.c
              ${standee_reference_gl_source}/README.md ${standee_reference_gl_source}/LICENSE
        DESTINATION ${standee_reference_gl_dir})
set(standee_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Standee)
install(EXPORT StandeeTargets NAMESPACE Standee:: DESTINATION ${standee_cmake_dir})
configure_package_config_file(StandeeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/StandeeConfig.cmake
                              INSTALL_DESTINATION ${standee_cmake_dir} PATH_VARS standee_reference_gl_dir)
# A caller built against one version runs against any later one (the ABI policy).
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/StandeeConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY AnyNewerVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/StandeeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/StandeeConfigVersion.cmake
        DESTINATION ${standee_cmake_dir})
# -lstandee_runtime finds the shared library when there is one; a static-only install needs the
# C++ standard library on every link, not only with --static.
if(STANDEE_RUNTIME_SHARED)
  set(STANDEE_PC_LIBS "-L\${libdir} -lstandee_runtime")
  set(STANDEE_PC_LIBS_PRIVATE "-lstdc++ -lm")
else()
  set(STANDEE_PC_LIBS "-L\${libdir} -lstandee_runtime -lstdc++ -lm")
  set(STANDEE_PC_LIBS_PRIVATE "")
endif()
configure_file(standee-runtime.pc.in ${CMAKE_CURRENT_BINARY_DIR}/standee-runtime.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/standee-runtime.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
