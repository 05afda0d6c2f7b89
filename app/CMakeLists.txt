# Thin mains: argument parsing, windows and the hand-off to core/ and ui/.
add_executable(standee-cli cli_main.cpp)
target_link_libraries(standee-cli PRIVATE standee_authoring standee_options)

if(STANDEE_BUILD_GUI)
  add_executable(standee editor_main.cpp)
  target_link_libraries(standee PRIVATE standee_ui standee_options)
  add_executable(standee-viewer viewer_main.cpp)
  target_link_libraries(standee-viewer PRIVATE standee_render standee_runtime standee_options)
endif()
