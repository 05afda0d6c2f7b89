# Every dependency comes from a Debian package (see scripts/deps.sh): one place finds them all.
# The runtime needs Eigen, nlohmann_json and stb only.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# CGAL is GPL: only standee_authoring may link it (tests/arch checks the sources too). A
# runtime-only build does not look for it.
if(NOT STANDEE_RUNTIME_ONLY)
  set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
  find_package(CGAL REQUIRED)
endif()

if(STANDEE_BUILD_GUI)
  find_package(OpenGL REQUIRED)
  find_package(glfw3 3.3 REQUIRED)
  find_package(glm REQUIRED)
  # Debian's libimgui-dev ships the core as a static library; link its static flags (it needs libstb).
  pkg_check_modules(IMGUI_STATIC REQUIRED imgui)
  execute_process(COMMAND ${PKG_CONFIG_EXECUTABLE} --static --libs imgui
                  OUTPUT_VARIABLE IMGUI_STATIC_LIBS OUTPUT_STRIP_TRAILING_WHITESPACE)
  separate_arguments(IMGUI_STATIC_LIBS UNIX_COMMAND "${IMGUI_STATIC_LIBS}")
  # The GLFW and OpenGL3 backends are shipped as sources under the package's doc folder.
  set(STANDEE_IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends
      CACHE PATH "Folder with imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp")
  add_library(standee_imgui_backends STATIC
    ${STANDEE_IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp
    ${STANDEE_IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
  find_path(STANDEE_IMGUI_BACKEND_INCLUDE imgui_impl_glfw.h PATH_SUFFIXES imgui/backends REQUIRED)
  target_include_directories(standee_imgui_backends SYSTEM PUBLIC ${IMGUI_STATIC_INCLUDE_DIRS}
    ${STANDEE_IMGUI_BACKEND_INCLUDE})
  target_link_libraries(standee_imgui_backends PUBLIC ${IMGUI_STATIC_LIBS} glfw OpenGL::GL ${CMAKE_DL_LIBS})
  # The backend's own GL loader in Debian's 1.86 writes one entry past its function table
  # (caught by UBSan); use libGL's exported prototypes instead, through our gl.h.
  set_source_files_properties(${STANDEE_IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp PROPERTIES
    COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
    COMPILE_OPTIONS "-include;${PROJECT_SOURCE_DIR}/ui/render/include/standee/render/gl.h")
  # Third-party sources: no -Werror for code we do not own.
  target_compile_options(standee_imgui_backends PRIVATE -w)
  if(STANDEE_SANITIZE)
    target_compile_options(standee_imgui_backends PRIVATE -fsanitize=address,undefined)
  endif()
endif()
