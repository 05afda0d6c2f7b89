# Thin mains: argument parsing, windows and the hand-off to core/ and ui/.
# allocation_counter.cpp replaces the global allocator of the programs that link it: standee-cli
# (for `bench`) and the tests that check that per-frame work allocates nothing (one counter, which
# sees operator new in every form and, outside ASan, malloc and the aligned allocators: Eigen's).
add_library(standee_allocation_counter OBJECT allocation_counter.cpp)
target_include_directories(standee_allocation_counter INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(standee_allocation_counter PRIVATE Eigen3::Eigen standee_options)
# The one command-line parser of the three programs.
add_library(standee_command_line STATIC command_line.cpp)
target_include_directories(standee_command_line PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(standee_command_line PUBLIC standee_runtime PRIVATE standee_options)
add_executable(standee-cli
  cli/main.cpp
  cli/cli.cpp
  cli/bench.cpp
  cli/build.cpp
  cli/export.cpp
  cli/import.cpp
  cli/interpolate.cpp
  cli/interpolate_table.cpp
  cli/lambda.cpp
  cli/mannequin.cpp
  cli/mannequin_clips.cpp
  cli/mesh.cpp
  cli/propose_joints.cpp
  cli/quality.cpp
  cli/real_art.cpp
  cli/render.cpp
  cli/shape_pair.cpp
  cli/transition_strip.cpp
  cli/validate.cpp)
target_link_libraries(standee-cli PRIVATE standee_authoring standee_allocation_counter standee_command_line
  standee_options)
target_compile_definitions(standee-cli PRIVATE STANDEE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(STANDEE_BUILD_GUI)
  # The perspective `render` uses the OpenGL renderer; without the GUI only --ortho exists.
  target_link_libraries(standee-cli PRIVATE standee_render)
  target_compile_definitions(standee-cli PRIVATE STANDEE_CLI_HAS_GL=1)
  add_executable(standee editor_main.cpp window_options.cpp)
  target_link_libraries(standee PRIVATE standee_ui standee_command_line standee_options)
  add_executable(standee-viewer viewer_main.cpp window_options.cpp)
  target_link_libraries(standee-viewer PRIVATE standee_render standee_runtime standee_command_line standee_options)
endif()
