# Fuzz targets (libFuzzer's entry point, LLVMFuzzerTestOneInput): what reads bytes from outside.
# With RELOC_FUZZ (clang) they are libFuzzer programs (scripts/fuzz runs them for a bounded time);
# otherwise each is linked with fuzz_driver.cpp, which runs it once per file. Either way ctest runs
# every target over its corpus (corpus/NAME: seeds, and every input that once crashed, kept as a
# regression test), so a fixed crash stays fixed in every build.
function(reloc_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;EXTRA_CORPUS" ${ARGN})
  if(RELOC_FUZZ)
    add_executable(fuzz_${name} ${ARG_SOURCES})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(run_once -runs=0)
  else()
    add_executable(fuzz_${name} ${ARG_SOURCES} fuzz_driver.cpp)
    set(run_once)
  endif()
  reloc_target_defaults(fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  set_target_properties(fuzz_${name} PROPERTIES OUTPUT_NAME fuzz-${name})
  add_test(NAME fuzz.${name}.corpus
           COMMAND fuzz_${name} ${run_once} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${ARG_EXTRA_CORPUS})
  set_tests_properties(fuzz.${name}.corpus PROPERTIES LABELS "unit;fuzz")
  add_dependencies(reloc_unit_tests fuzz_${name})
endfunction()

# The scenarios the project ships are seeds too.
reloc_fuzz_target(scenario SOURCES scenario_fuzz.cpp LIBS reloc::common
                  EXTRA_CORPUS ${PROJECT_SOURCE_DIR}/scenarios)
reloc_fuzz_target(topics SOURCES topics_fuzz.cpp LIBS reloc::relocator_node)
reloc_fuzz_target(mrclam SOURCES mrclam_fuzz.cpp LIBS reloc::dataset)
target_compile_definitions(fuzz_mrclam PRIVATE RELOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
reloc_fuzz_target(recording SOURCES recording_fuzz.cpp LIBS reloc::node)

# fuzz-seeds DIR: writes the seed inputs of the binary corpora (topics, recording) from real
# samples, for when a topic type changes (the corpus is kept in the repository).
reloc_executable(fuzz_seeds OUTPUT_NAME fuzz-seeds SOURCES make_seeds.cpp LIBS reloc::node)
