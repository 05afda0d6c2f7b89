# standee_authoring: document, import, meshing, fitting, transition build, saving. GPL-3.0-or-later.
# May use everything the runtime uses plus CGAL; must not include ImGui, GLFW or GL (tests/arch).
add_library(standee_authoring STATIC
  # import: drawings in: folders, sheets, atlases, ORA, layer names
  src/import/import_art.cpp
  src/import/import_ora.cpp
  src/import/import_psd.cpp
  src/import/layers.cpp
  src/import/reimport.cpp
  src/import/zip_archive.cpp
  # mesh: masks, outlines and the alpha meshes of drawings
  src/mesh/alpha_mesh.cpp
  src/mesh/contours.cpp
  src/mesh/mesh_build.cpp
  src/mesh/mesh_cover.cpp
  # fit: correspondence, fold-free maps and the BDH fit of a keyframe pair
  src/fit/bdh_build.cpp
  src/fit/cauchy.cpp
  src/fit/fold_free_map.cpp
  src/fit/frame_certificate.cpp
  src/fit/outline_correspondence.cpp
  # build: transitions and whole projects built, automatic λ, the package
  src/build/auto_lambda.cpp
  src/build/package_export.cpp
  src/build/project_build.cpp
  src/build/transition_build.cpp
  # document: the edited document, its commands and history, saving
  src/document/animation_authoring.cpp
  src/document/atomic_file.cpp
  src/document/build_staging.cpp
  src/document/document_commands.cpp
  src/document/edit_document.cpp
  src/document/history.cpp
  src/document/project_edits.cpp
  src/document/project_files.cpp
  # reports: quality, interpolation and real-art reports, the runtime bench, transition strips
  src/reports/interpolation_report.cpp
  src/reports/morph_comparison.cpp
  src/reports/quality_report.cpp
  src/reports/real_art_report.cpp
  src/reports/runtime_bench.cpp
  src/reports/software_raster.cpp
  src/reports/transition_strip.cpp
  # sample: the bundled mannequin
  src/sample/mannequin.cpp
  src/sample/mannequin_clips.cpp)
target_include_directories(standee_authoring PUBLIC include)
find_package(Threads REQUIRED)
target_link_libraries(standee_authoring PUBLIC standee_runtime PRIVATE standee_options CGAL::CGAL Threads::Threads)
