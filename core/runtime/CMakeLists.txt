# standee_runtime: what engines link. MIT-licensed (LICENSE beside this file).
# May use Eigen, nlohmann_json and stb_image only: no CGAL, no GL, no ImGui (tests/arch checks).
add_library(standee_runtime STATIC
  src/animation.cpp
  src/atlas.cpp
  src/c_api.cpp
  src/build_inputs.cpp
  src/character.cpp
  src/deflate.cpp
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
target_include_directories(standee_runtime PUBLIC include)
target_link_libraries(standee_runtime
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE standee_options)
# stb's implementation is third-party code: build it with Debian's headers, without our warnings.
target_include_directories(standee_runtime SYSTEM PRIVATE ${STB_INCLUDE_DIRS})
set_source_files_properties(src/stb_png.cpp PROPERTIES COMPILE_OPTIONS "-w")
