# Tests mirror the source tree. Every test is registered with CTest and labelled:
#   core  — headless unit and property tests of core/runtime and core/authoring
#   app   — the command-line programs, run as a user would
#   gui   — the real editor and viewer under xvfb-run (Mesa llvmpipe), screenshots read back
find_package(GTest REQUIRED)
include(GoogleTest)

set(STANDEE_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# standee_add_test(NAME LABEL label SOURCES ... LIBS ... [PROPERTIES name value ...]
#                  [WHOLE_SUITES Suite ...])
# A property value is one word: gtest_discover_tests flattens the list, so "a;b" would set a to a
# and take b for the next property's name (a test needing both fixtures requires animated_package,
# whose setup requires mannequin_package: ctest adds and orders both).
# Every test is its own process, except the WHOLE_SUITES: suites whose tests share an expensive
# setup (SetUpTestSuite: a built character) run as one CTest test each, "Suite.*", so the setup
# runs once instead of once per test.
function(standee_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS;PROPERTIES;WHOLE_SUITES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} standee_options GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    STANDEE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STANDEE_TEST_DATA_DIR="${STANDEE_TEST_DATA_DIR}"
    STANDEE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(filter "")
  foreach(suite IN LISTS ARG_WHOLE_SUITES)
    add_test(NAME ${suite}.* COMMAND ${name} --gtest_filter=${suite}.*)
    set_tests_properties(${suite}.* PROPERTIES LABELS ${ARG_LABEL} ${ARG_PROPERTIES})
    string(APPEND filter "${suite}.*:")
  endforeach()
  if(filter)
    gtest_discover_tests(${name} TEST_FILTER "-${filter}" PROPERTIES LABELS ${ARG_LABEL} ${ARG_PROPERTIES}
                         DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} ${ARG_PROPERTIES} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

standee_add_test(arch_test LABEL core SOURCES arch/dependency_direction_test.cpp LIBS standee_runtime)

# Instances of one package on four threads (C++ and C ABI); also built and run under
# ThreadSanitizer by scripts/test.sh (-DSTANDEE_TSAN=ON, this target only).
find_package(Threads REQUIRED)
standee_add_test(instance_threads_test LABEL core SOURCES core/runtime/instance_threads_test.cpp
                 LIBS standee_runtime Threads::Threads)

standee_add_test(runtime_test LABEL core
  SOURCES
    core/runtime/animation_test.cpp
    core/runtime/frame_test.cpp
    core/runtime/image_test.cpp
    core/runtime/project_json_test.cpp
    core/runtime/views_test.cpp
  LIBS standee_runtime)

standee_add_test(authoring_test LABEL core
  SOURCES
    core/authoring/mesh/alpha_mesh_test.cpp
    core/authoring/document/atomic_file_test.cpp
    core/authoring/build/auto_lambda_test.cpp
    core/authoring/mesh/contours_test.cpp
    core/authoring/document/edit_document_test.cpp
    core/authoring/import/import_art_test.cpp
    core/authoring/import/import_folder_test.cpp
    core/authoring/sample/mannequin_test.cpp
    core/authoring/mesh/outward_outline_test.cpp
    core/authoring/document/project_files_test.cpp
  LIBS standee_authoring)

standee_add_test(cli_test LABEL app SOURCES app/cli_test.cpp LIBS standee_authoring
                 PROPERTIES FIXTURES_REQUIRED animated_package)
target_compile_definitions(cli_test PRIVATE STANDEE_BUILT_MANNEQUIN="${CMAKE_CURRENT_BINARY_DIR}/c_api_data/mannequin.json")
standee_add_test(command_line_test LABEL app SOURCES app/command_line_test.cpp LIBS standee_command_line)

# Fixture: a copy of the whole sample character, built and exported as a package, in this test run
# (used by the C ABI test and the golden renders).
add_test(NAME mannequin_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/c_api/make_package.sh $<TARGET_FILE:standee-cli>
                                        ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/c_api_data)
set_tests_properties(mannequin_package PROPERTIES FIXTURES_SETUP mannequin_package LABELS app)

# Fixture: the animated mannequin (docs/animation.md), from the built copy above; its package.
add_test(NAME animated_package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/animation/make_animated_package.sh $<TARGET_FILE:standee-cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/c_api_data ${CMAKE_CURRENT_BINARY_DIR}/animated_data)
set_tests_properties(animated_package PROPERTIES FIXTURES_REQUIRED mannequin_package FIXTURES_SETUP animated_package
                                                 LABELS app)

# The C ABI from C: every entry point on the package.
add_executable(c_api_test c_api/c_api_test.c)
target_link_libraries(c_api_test PRIVATE standee_runtime standee_options)
set_target_properties(c_api_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME c_api_test COMMAND c_api_test ${CMAKE_CURRENT_BINARY_DIR}/c_api_data/mannequin.stdpkg
                                    ${CMAKE_CURRENT_BINARY_DIR}/animated_data/animated.stdpkg)
set_tests_properties(c_api_test PROPERTIES FIXTURES_REQUIRED "mannequin_package;animated_package" LABELS app)
# An older caller: the same C test compiled against standee.h as it was at ABI version 3 (a frozen
# copy), linked with today's library, must pass (the ABI policy in standee.h).
add_executable(c_api_abi3_test c_api/c_api_test.c)
target_include_directories(c_api_abi3_test BEFORE PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/c_api/abi3)
target_link_libraries(c_api_abi3_test PRIVATE standee_runtime standee_options)
set_target_properties(c_api_abi3_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_test(NAME c_api_abi3_test COMMAND c_api_abi3_test ${CMAKE_CURRENT_BINARY_DIR}/c_api_data/mannequin.stdpkg
                                          ${CMAKE_CURRENT_BINARY_DIR}/animated_data/animated.stdpkg)
set_tests_properties(c_api_abi3_test PROPERTIES FIXTURES_REQUIRED "mannequin_package;animated_package" LABELS app)
add_dependencies(cli_test standee-cli)

# Golden renders of the built mannequin (tests/data/golden/); `rebaseline_golden` rewrites them.
standee_add_test(golden_test LABEL app SOURCES app/golden_test.cpp LIBS standee_runtime
                 PROPERTIES FIXTURES_REQUIRED animated_package)
target_compile_definitions(golden_test PRIVATE
  STANDEE_GOLDEN_PROJECT="${CMAKE_CURRENT_BINARY_DIR}/c_api_data/mannequin.json"
  STANDEE_GOLDEN_ANIMATED="${CMAKE_CURRENT_BINARY_DIR}/animated_data/animated.stdpkg")
add_dependencies(golden_test standee-cli)
add_custom_target(rebaseline_golden
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/rebaseline_golden.sh $<TARGET_FILE:standee-cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/golden_rebaseline
  DEPENDS standee-cli
  COMMENT "Re-baselining tests/data/golden/ from a fresh build of the mannequin"
  VERBATIM)

if(STANDEE_BUILD_GUI)
  # Runs the real programs in a virtual X server (xvfb-run); the test binary needs no display.
  standee_add_test(gui_test LABEL gui SOURCES gui/gui_test.cpp LIBS standee_runtime
                   PROPERTIES FIXTURES_REQUIRED animated_package)
  target_compile_definitions(gui_test PRIVATE
    STANDEE_ANIMATED_PACKAGE="${CMAKE_CURRENT_BINARY_DIR}/animated_data/animated.stdpkg")
  # Real input events (xdotool) into the real editor on its own Xvfb screen.
  standee_add_test(editor_e2e_test LABEL gui SOURCES gui/editor_e2e_test.cpp LIBS standee_authoring
    PROPERTIES RUN_SERIAL TRUE FIXTURES_REQUIRED animated_package)  # timing-sensitive: never beside another test
  add_dependencies(editor_e2e_test standee standee-cli)
  add_dependencies(gui_test standee standee-viewer standee-cli)
  # standee-viewer on scene files: goldens (tests/data/golden/viewer_*.png), stereo, paths, bad packages.
  standee_add_test(viewer_scene_test LABEL gui SOURCES gui/viewer_scene_test.cpp LIBS standee_runtime
                   PROPERTIES FIXTURES_REQUIRED animated_package)
  target_compile_definitions(viewer_scene_test PRIVATE
    STANDEE_VIEWER_PACKAGE="${CMAKE_CURRENT_BINARY_DIR}/c_api_data/mannequin.stdpkg"
    STANDEE_VIEWER_ANIMATED_PACKAGE="${CMAKE_CURRENT_BINARY_DIR}/animated_data/animated.stdpkg")
  add_dependencies(viewer_scene_test standee-viewer standee-cli)
  # The viewer's files and eyes, headless (no GL calls).
  standee_add_test(viewer_files_test LABEL core SOURCES ui/render/viewer_files_test.cpp ui/render/viewer_navigation_test.cpp
    LIBS standee_render)
  # The editor's shortcut table, headless.
  standee_add_test(shortcuts_test LABEL core SOURCES ui/shortcuts_test.cpp LIBS standee_ui)
  target_include_directories(shortcuts_test PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)
  standee_add_test(native_dialog_test LABEL core SOURCES ui/native_dialog_test.cpp LIBS standee_ui)
  target_include_directories(native_dialog_test PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)
endif()

find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME format_check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh)
  set_tests_properties(format_check PROPERTIES LABELS core)
endif()
# The naming rules (.clang-tidy), once: in the normal build, not again in the sanitizer builds.
find_program(CLANG_TIDY NAMES clang-tidy-14 clang-tidy)
if(CLANG_TIDY AND NOT STANDEE_SANITIZE AND NOT STANDEE_TSAN)
  add_test(NAME naming_check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/naming_check.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(naming_check PROPERTIES LABELS core)
endif()
# BDH engine (issue 4): runtime per-frame interpolators and the authoring precompute.
standee_add_test(mesh2_test LABEL core SOURCES core/runtime/mesh2_test.cpp LIBS standee_authoring)
standee_add_test(shape_interpolation_test LABEL core SOURCES core/runtime/shape_interpolation_test.cpp
                 LIBS standee_authoring standee_allocation_counter)
standee_add_test(cauchy_test LABEL core SOURCES core/authoring/fit/cauchy_test.cpp LIBS standee_authoring)
standee_add_test(bdh_build_test LABEL core SOURCES core/authoring/fit/bdh_build_test.cpp LIBS standee_authoring)
standee_add_test(transition_build_test LABEL core SOURCES core/authoring/build/transition_build_test.cpp
                 LIBS standee_authoring standee_allocation_counter)
standee_add_test(project_build_test LABEL core SOURCES core/authoring/build/project_build_test.cpp LIBS standee_authoring)
standee_add_test(fold_free_map_test LABEL core SOURCES core/authoring/fit/fold_free_map_test.cpp
                 LIBS standee_authoring)
standee_add_test(outline_correspondence_test LABEL core SOURCES core/authoring/fit/outline_correspondence_test.cpp
                 LIBS standee_authoring)
standee_add_test(frame_certificate_test LABEL core SOURCES core/authoring/fit/frame_certificate_test.cpp
                 LIBS standee_authoring)
standee_add_test(character_test LABEL core SOURCES core/authoring/build/character_test.cpp
                 LIBS standee_authoring standee_allocation_counter PROPERTIES FIXTURES_REQUIRED animated_package
                 WHOLE_SUITES BuiltCharacter)
standee_add_test(real_art_report_test LABEL core SOURCES core/authoring/reports/real_art_report_test.cpp LIBS standee_authoring)
standee_add_test(animation_authoring_test LABEL core SOURCES core/authoring/document/animation_authoring_test.cpp
                 LIBS standee_authoring standee_allocation_counter WHOLE_SUITES AnimatedCharacter)

# Benchmarks (Google Benchmark; not registered with CTest). Timing sanitized code means nothing,
# so the sanitizer build skips them.
if(STANDEE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(standee_bench_bdh bench/bdh_bench.cpp)
  target_link_libraries(standee_bench_bdh PRIVATE standee_authoring standee_options benchmark::benchmark)
  add_executable(standee_bench_meshing bench/meshing_bench.cpp)
  target_link_libraries(standee_bench_meshing PRIVATE standee_authoring standee_options benchmark::benchmark)
  target_include_directories(standee_bench_meshing PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(standee_bench_meshing PRIVATE STANDEE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(standee_bench_fold_free bench/fold_free_bench.cpp)
  target_link_libraries(standee_bench_fold_free PRIVATE standee_authoring standee_options benchmark::benchmark)
  target_include_directories(standee_bench_fold_free PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  add_executable(standee_bench_correspondence bench/correspondence_bench.cpp)
  target_link_libraries(standee_bench_correspondence PRIVATE standee_authoring standee_options benchmark::benchmark)
  target_include_directories(standee_bench_correspondence PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  add_executable(standee_bench_runtime bench/runtime_bench.cpp)
  target_link_libraries(standee_bench_runtime PRIVATE standee_authoring standee_allocation_counter standee_options
                                                    benchmark::benchmark)
  target_include_directories(standee_bench_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(standee_bench_runtime PRIVATE STANDEE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Reliability (issue 10): the save routine under SIGKILL and injected I/O failures
# (docs/reliability.md).
add_executable(save_torture reliability/save_torture.cpp)
target_link_libraries(save_torture PRIVATE standee_authoring standee_options)
standee_add_test(save_reliability_test LABEL reliability SOURCES reliability/save_reliability_test.cpp
                 LIBS standee_authoring PROPERTIES TIMEOUT 300)
target_include_directories(save_reliability_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/reliability)
target_compile_definitions(save_reliability_test PRIVATE STANDEE_SAVE_TORTURE="$<TARGET_FILE:save_torture>")
add_dependencies(save_reliability_test save_torture)

# Format evolution (issue 10, item 5): one committed sample per version of every format, migrated
# and compared with its golden (tests/formats/README.md). `regenerate_format_samples` rewrites them.
standee_add_test(format_evolution_test LABEL core SOURCES formats/format_evolution_test.cpp LIBS standee_authoring)
add_executable(make_format_samples formats/make_format_samples.cpp)
target_link_libraries(make_format_samples PRIVATE standee_authoring standee_options)
add_custom_target(regenerate_format_samples
  COMMAND make_format_samples ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/formats
  COMMENT "Rewriting the format samples of tests/formats/ from the mannequin"
  VERBATIM)

# Fuzzing (issue 10, item 3): the fuzz targets themselves build only with -DSTANDEE_FUZZ=ON and
# clang (tests/fuzz, scripts/fuzz.sh); every input they crashed on is replayed here.
# Each target's regressions and its seeds (tests/fuzz/seeds.cmake), listed for the test as
# "target path" lines.
standee_add_test(fuzz_regressions_test LABEL core SOURCES fuzz/fuzz_regressions_test.cpp LIBS standee_authoring)
target_include_directories(fuzz_regressions_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds.cmake)
set(fuzz_seed_list ${CMAKE_CURRENT_BINARY_DIR}/fuzz_seed_files.txt)
set(fuzz_seed_lines "")
foreach(target ${STANDEE_FUZZ_TARGETS})
  standee_fuzz_seed_files(${target} seeds)
  foreach(seed ${seeds})
    string(APPEND fuzz_seed_lines "${target} ${seed}\n")
  endforeach()
endforeach()
file(WRITE ${fuzz_seed_list} "${fuzz_seed_lines}")
target_compile_definitions(fuzz_regressions_test PRIVATE STANDEE_FUZZ_SEED_LIST="${fuzz_seed_list}")
