# ui/render (standee_render): the OpenGL 3.3 renderer; ui (standee_ui): the ImGui editor.
include(EmbedResources)
# The reference renderer (MIT, render/reference/): the morph shaders and the draw routine that the
# editor, the viewer and `render` use, and that engines port. Plain C; links GL, not our C++.
add_library(standee_reference_gl STATIC render/reference/standee_gl.c)
set_target_properties(standee_reference_gl PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_include_directories(standee_reference_gl PUBLIC render/reference)
target_link_libraries(standee_reference_gl PUBLIC standee_runtime OpenGL::GL PRIVATE standee_options m)

standee_embed_text(${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp standee::render::shaders
  ${PROJECT_SOURCE_DIR}/resources/shaders/ground.vert
  ${PROJECT_SOURCE_DIR}/resources/shaders/ground.frag)
# The viewer's scene: sky, lit props and ground, contact shadows, overlay text.
standee_embed_text(${CMAKE_CURRENT_BINARY_DIR}/viewer_shaders.cpp standee::render::viewer_shaders
  ${PROJECT_SOURCE_DIR}/resources/shaders/sky.vert
  ${PROJECT_SOURCE_DIR}/resources/shaders/sky.frag
  ${PROJECT_SOURCE_DIR}/resources/shaders/lit.vert
  ${PROJECT_SOURCE_DIR}/resources/shaders/lit.frag
  ${PROJECT_SOURCE_DIR}/resources/shaders/shadow.vert
  ${PROJECT_SOURCE_DIR}/resources/shaders/shadow.frag
  ${PROJECT_SOURCE_DIR}/resources/shaders/text.vert
  ${PROJECT_SOURCE_DIR}/resources/shaders/text.frag
  ${PROJECT_SOURCE_DIR}/resources/shaders/terrain.vert
  ${PROJECT_SOURCE_DIR}/resources/shaders/terrain.frag)

add_library(standee_render STATIC
  render/src/offscreen.cpp
  render/src/scene_renderer.cpp
  render/src/run_options.cpp
  render/src/window.cpp
  render/src/camera_path.cpp
  render/src/environment_renderer.cpp
  render/src/scene_file.cpp
  render/src/text_overlay.cpp
  render/src/view_target.cpp
  render/src/viewer.cpp
  render/src/viewer_navigation.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_shaders.cpp)
target_include_directories(standee_render PUBLIC render/include)
target_link_libraries(standee_render PUBLIC standee_runtime standee_reference_gl glm::glm glfw OpenGL::GL
  PRIVATE standee_options)

add_library(standee_ui STATIC
  src/build_job.cpp
  src/editor.cpp
  src/file_browser.cpp
  src/import_dialog.cpp
  src/key_presses.cpp
  src/native_dialog.cpp
  src/recent_files.cpp
  src/shortcuts.cpp
  src/textures.cpp
  src/panels/coverage_panel.cpp
  src/panels/canvas_panel.cpp
  src/panels/inspector_panel.cpp
  src/panels/orbit_bar.cpp
  src/panels/preview_panel.cpp
  src/panels/problems_panel.cpp
  src/panels/timeline.cpp)
target_include_directories(standee_ui PUBLIC include PRIVATE src)
target_link_libraries(standee_ui PUBLIC standee_authoring standee_render standee_imgui_backends PRIVATE standee_options)
