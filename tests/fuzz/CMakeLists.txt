# libFuzzer targets (issue 10, item 3; docs/reliability.md §3). Built only with -DSTANDEE_FUZZ=ON
# and clang; every library is then instrumented and checked by ASan + UBSan (cmake/StandeeOptions).
# scripts/fuzz.sh builds and runs them: `scripts/fuzz.sh 20` gives each 20 s (what CI does).
#
# Adding a target (e.g. a new importer):
#   1. tests/fuzz/fuzz_NAME.cpp defining LLVMFuzzerTestOneInput (see fuzz_png.cpp), calling the
#      loader on the bytes and checking a property of what loads (fuzz::require);
#   2. its seed files (our own files, small) in seeds.cmake, and one standee_add_fuzzer() call below;
# scripts/fuzz.sh picks every target up from the list this file writes.

set(STANDEE_FUZZ_LIST ${CMAKE_BINARY_DIR}/fuzz/targets.txt)
file(WRITE ${STANDEE_FUZZ_LIST} "")
add_custom_target(standee_fuzz)

# standee_add_fuzzer(NAME SOURCE file LIBS ... [DICT file]); its seeds: STANDEE_FUZZ_SEEDS_NAME
# (seeds.cmake).
function(standee_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE;DICT" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCE})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} standee_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(standee_fuzz ${name})
  set(seed_dir ${CMAKE_BINARY_DIR}/fuzz/seeds/${name})
  file(REMOVE_RECURSE ${seed_dir})
  file(MAKE_DIRECTORY ${seed_dir})
  standee_fuzz_seed_files(${name} seeds)
  foreach(seed ${seeds})
    # Flattened names: the same file name in two folders must not collide.
    file(RELATIVE_PATH relative ${PROJECT_SOURCE_DIR} ${seed})
    string(REPLACE "/" "__" flat ${relative})
    configure_file(${seed} ${seed_dir}/${flat} COPYONLY)
  endforeach()
  if(NOT seeds)
    message(FATAL_ERROR "fuzz target ${name}: no seed file matches ${STANDEE_FUZZ_SEEDS_${name}}")
  endif()
  set(dict "-")
  if(ARG_DICT)
    set(dict ${ARG_DICT})
  endif()
  file(APPEND ${STANDEE_FUZZ_LIST} "${name} ${dict}\n")
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/seeds.cmake)
set(json_dict ${CMAKE_CURRENT_SOURCE_DIR}/json.dict)

standee_add_fuzzer(fuzz_project_json SOURCE fuzz_project_json.cpp LIBS standee_runtime DICT ${json_dict})
standee_add_fuzzer(fuzz_png SOURCE fuzz_png.cpp LIBS standee_runtime)
standee_add_fuzzer(fuzz_package SOURCE fuzz_package.cpp LIBS standee_runtime)
standee_add_fuzzer(fuzz_transition SOURCE fuzz_transition.cpp LIBS standee_runtime)
standee_add_fuzzer(fuzz_recovery SOURCE fuzz_recovery.cpp LIBS standee_authoring DICT ${json_dict})
if(fuzz_ora IN_LIST STANDEE_FUZZ_TARGETS)
  standee_add_fuzzer(fuzz_ora SOURCE fuzz_ora.cpp LIBS standee_authoring)
  standee_add_fuzzer(fuzz_atlas SOURCE fuzz_atlas.cpp LIBS standee_authoring DICT ${json_dict})
  standee_add_fuzzer(fuzz_grid_sheet SOURCE fuzz_grid_sheet.cpp LIBS standee_authoring)
  standee_add_fuzzer(fuzz_psd SOURCE fuzz_psd.cpp LIBS standee_authoring)
endif()
