# The seed files of every fuzz target (our own small files), written once: the fuzz build copies
# them into each target's seed folder (tests/fuzz/CMakeLists.txt), and fuzz_regressions_test
# replays them with the target's regressions (tests/CMakeLists.txt), so no replay runs zero inputs.
# One variable per target: STANDEE_FUZZ_SEEDS_<target>, files or globs.
set(_formats ${PROJECT_SOURCE_DIR}/tests/formats)
set(_seeds ${PROJECT_SOURCE_DIR}/tests/fuzz/seeds)
set(STANDEE_FUZZ_TARGETS fuzz_project_json fuzz_png fuzz_package fuzz_transition fuzz_recovery)
set(STANDEE_FUZZ_SEEDS_fuzz_project_json ${_formats}/project/*.json ${PROJECT_SOURCE_DIR}/projects/mannequin/mannequin.json)
set(STANDEE_FUZZ_SEEDS_fuzz_png ${_seeds}/png/*.png ${PROJECT_SOURCE_DIR}/tests/data/png/*.png
    ${PROJECT_SOURCE_DIR}/projects/mannequin/drawings/head/*.png)
set(STANDEE_FUZZ_SEEDS_fuzz_package ${_formats}/package/*.stdpkg)
set(STANDEE_FUZZ_SEEDS_fuzz_transition ${_formats}/transition/*.sdt)
set(STANDEE_FUZZ_SEEDS_fuzz_recovery ${_formats}/recovery/*.recovery.json)
# The importers of sprite sheets, JSON atlases, OpenRaster and Photoshop files (core/authoring/import/import_art.h).
if(EXISTS ${PROJECT_SOURCE_DIR}/core/authoring/include/standee/authoring/import/import_art.h)
  list(APPEND STANDEE_FUZZ_TARGETS fuzz_ora fuzz_atlas fuzz_grid_sheet fuzz_psd)
  set(STANDEE_FUZZ_SEEDS_fuzz_ora ${_seeds}/ora/*.ora ${PROJECT_SOURCE_DIR}/tests/data/import/*.ora)
  set(STANDEE_FUZZ_SEEDS_fuzz_atlas ${_seeds}/atlas/*.json)
  set(STANDEE_FUZZ_SEEDS_fuzz_grid_sheet ${_seeds}/grid_sheet/*)
  # Ours (tests/support/psd_writer.h: groups, masks, ZIP, 16 bits; PsdSeeds.AreTheWritersOutput
  # keeps them current) and ImageMagick's.
  set(STANDEE_FUZZ_SEEDS_fuzz_psd ${_seeds}/psd/*.psd ${PROJECT_SOURCE_DIR}/tests/data/import/*.psd)
endif()

# standee_fuzz_seed_files(TARGET OUT): the seed files of TARGET, sorted per pattern.
function(standee_fuzz_seed_files target out)
  set(files)
  foreach(pattern ${STANDEE_FUZZ_SEEDS_${target}})
    file(GLOB_RECURSE matches LIST_DIRECTORIES false CONFIGURE_DEPENDS ${pattern})
    list(SORT matches)
    list(APPEND files ${matches})
  endforeach()
  set(${out} ${files} PARENT_SCOPE)
endfunction()
