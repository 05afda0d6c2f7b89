# Thin mains: argument parsing, windows and the hand-off to core/ and ui/.
# allocation_counter.cpp replaces the global allocator of standee-cli only (for `bench`).
add_executable(standee-cli cli_main.cpp allocation_counter.cpp)
target_link_libraries(standee-cli PRIVATE standee_authoring standee_options)
target_compile_definitions(standee-cli PRIVATE STANDEE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(STANDEE_BUILD_GUI)
  # The perspective `render` uses the OpenGL renderer; without the GUI only --ortho exists.
  target_link_libraries(standee-cli PRIVATE standee_render)
  target_compile_definitions(standee-cli PRIVATE STANDEE_CLI_HAS_GL=1)
  add_executable(standee editor_main.cpp)
  target_link_libraries(standee PRIVATE standee_ui standee_options)
  add_executable(standee-viewer viewer_main.cpp)
  target_link_libraries(standee-viewer PRIVATE standee_render standee_runtime standee_options)
endif()
