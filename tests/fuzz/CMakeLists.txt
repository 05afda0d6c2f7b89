# libFuzzer targets (issue 10, item 3; docs/reliability.md §3). Built only with -DSTANDEE_FUZZ=ON
# and clang; every library is then instrumented and checked by ASan + UBSan (cmake/StandeeOptions).
# scripts/fuzz.sh builds and runs them: `scripts/fuzz.sh 20` gives each 20 s (what CI does).
#
# Adding a target (e.g. a new importer):
#   1. tests/fuzz/fuzz_NAME.cpp defining LLVMFuzzerTestOneInput (see fuzz_png.cpp), calling the
#      loader on the bytes and checking a property of what loads (fuzz::require);
#   2. one standee_add_fuzzer() call below, with its seed files (our own files, small);
#   3. an authoring loader's source file goes into STANDEE_FUZZ_AUTHORING_SOURCES.
# scripts/fuzz.sh picks every target up from the list this file writes.

set(STANDEE_FUZZ_LIST ${CMAKE_BINARY_DIR}/fuzz/targets.txt)
file(WRITE ${STANDEE_FUZZ_LIST} "")
add_custom_target(standee_fuzz)

# standee_add_fuzzer(NAME SOURCE file LIBS ... SEEDS files-or-globs ... [DICT file])
function(standee_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE;DICT" "LIBS;SEEDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCE})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} standee_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(standee_fuzz ${name})
  set(seed_dir ${CMAKE_BINARY_DIR}/fuzz/seeds/${name})
  file(REMOVE_RECURSE ${seed_dir})
  file(MAKE_DIRECTORY ${seed_dir})
  set(count 0)
  foreach(pattern ${ARG_SEEDS})
    file(GLOB_RECURSE matches LIST_DIRECTORIES false CONFIGURE_DEPENDS ${pattern})
    list(SORT matches)
    foreach(seed ${matches})
      # Flattened names: the same file name in two folders must not collide.
      file(RELATIVE_PATH relative ${PROJECT_SOURCE_DIR} ${seed})
      string(REPLACE "/" "__" flat ${relative})
      configure_file(${seed} ${seed_dir}/${flat} COPYONLY)
      math(EXPR count "${count} + 1")
    endforeach()
  endforeach()
  if(count EQUAL 0)
    message(FATAL_ERROR "fuzz target ${name}: no seed file matches ${ARG_SEEDS}")
  endif()
  set(dict "-")
  if(ARG_DICT)
    set(dict ${ARG_DICT})
  endif()
  file(APPEND ${STANDEE_FUZZ_LIST} "${name} ${dict}\n")
endfunction()

# The authoring loaders, without the meshing and building code (and CGAL) the fuzz build needs
# none of. Sources that do not exist (yet, or any more) are skipped.
set(STANDEE_FUZZ_AUTHORING_SOURCES)
foreach(name animation_authoring atomic_file document_commands edit_document history import_art import_folder import_ora layers
             project_files reimport zip_archive)
  set(source ${PROJECT_SOURCE_DIR}/core/authoring/src/${name}.cpp)
  if(EXISTS ${source})
    list(APPEND STANDEE_FUZZ_AUTHORING_SOURCES ${source})
  endif()
endforeach()
add_library(standee_fuzz_authoring STATIC ${STANDEE_FUZZ_AUTHORING_SOURCES})
target_include_directories(standee_fuzz_authoring PUBLIC ${PROJECT_SOURCE_DIR}/core/authoring/include)
target_link_libraries(standee_fuzz_authoring PUBLIC standee_runtime PRIVATE standee_options)

set(formats ${PROJECT_SOURCE_DIR}/tests/formats)
set(json_dict ${CMAKE_CURRENT_SOURCE_DIR}/json.dict)

standee_add_fuzzer(fuzz_project_json SOURCE fuzz_project_json.cpp LIBS standee_runtime DICT ${json_dict}
  SEEDS ${formats}/project/*.json ${PROJECT_SOURCE_DIR}/projects/mannequin/mannequin.json)
standee_add_fuzzer(fuzz_png SOURCE fuzz_png.cpp LIBS standee_runtime
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/png/*.png ${PROJECT_SOURCE_DIR}/tests/data/png/*.png
        ${PROJECT_SOURCE_DIR}/projects/mannequin/drawings/head/*.png)
standee_add_fuzzer(fuzz_package SOURCE fuzz_package.cpp LIBS standee_runtime
  SEEDS ${formats}/package/*.stdpkg)
standee_add_fuzzer(fuzz_transition SOURCE fuzz_transition.cpp LIBS standee_runtime
  SEEDS ${formats}/transition/*.sdt)
standee_add_fuzzer(fuzz_recovery SOURCE fuzz_recovery.cpp LIBS standee_fuzz_authoring DICT ${json_dict}
  SEEDS ${formats}/recovery/*.recovery.json)

# The importers of sprite sheets, JSON atlases and OpenRaster files (core/authoring/import_art.h).
if(EXISTS ${PROJECT_SOURCE_DIR}/core/authoring/include/standee/authoring/import_art.h)
  standee_add_fuzzer(fuzz_ora SOURCE fuzz_ora.cpp LIBS standee_fuzz_authoring
    SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/ora/*.ora ${PROJECT_SOURCE_DIR}/tests/data/import/*.ora)
  standee_add_fuzzer(fuzz_atlas SOURCE fuzz_atlas.cpp LIBS standee_fuzz_authoring DICT ${json_dict}
    SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/atlas/*.json)
  standee_add_fuzzer(fuzz_grid_sheet SOURCE fuzz_grid_sheet.cpp LIBS standee_fuzz_authoring
    SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/grid_sheet/*)
endif()
