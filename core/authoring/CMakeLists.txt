# standee_authoring: document, import, meshing, fitting, transition build, saving. GPL-3.0-or-later.
# May use everything the runtime uses plus CGAL; must not include ImGui, GLFW or GL (tests/arch).
add_library(standee_authoring STATIC
  src/alpha_mesh.cpp
  src/atomic_file.cpp
  src/auto_lambda.cpp
  src/contours.cpp
  src/document_commands.cpp
  src/edit_document.cpp
  src/fold_free_map.cpp
  src/history.cpp
  src/bdh_build.cpp
  src/cauchy.cpp
  src/import_art.cpp
  src/import_ora.cpp
  src/interpolation_report.cpp
  src/layers.cpp
  src/mesh_build.cpp
  src/outline_correspondence.cpp
  src/mesh_cover.cpp
  src/animation_authoring.cpp
  src/mannequin.cpp
  src/mannequin_clips.cpp
  src/package_export.cpp
  src/project_build.cpp
  src/project_files.cpp
  src/quality_report.cpp
  src/real_art_report.cpp
  src/reimport.cpp
  src/transition_build.cpp
  src/zip_archive.cpp)
target_include_directories(standee_authoring PUBLIC include)
find_package(Threads REQUIRED)
target_link_libraries(standee_authoring PUBLIC standee_runtime PRIVATE standee_options CGAL::CGAL Threads::Threads)
