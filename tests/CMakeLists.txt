# Unit tests (gtest, one executable per area) and multi-process integration tests (Python,
# standard library only, each on its own DDS domain so that ctest may run them in parallel).
include(GoogleTest)

add_library(reloc_test_support support/test_support.cpp)
add_library(reloc::test_support ALIAS reloc_test_support)
reloc_target_defaults(reloc_test_support)
target_include_directories(reloc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(reloc_test_support PUBLIC RELOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(reloc_test_support PUBLIC reloc::common GTest::gtest)

# Every unit-test and fuzz-target executable, for builds that need only those (scripts/fuzz).
add_custom_target(reloc_unit_tests)

function(reloc_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  reloc_target_defaults(${name})
  target_link_libraries(${name} PRIVATE reloc::test_support ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
  add_dependencies(reloc_unit_tests ${name})
endfunction()

reloc_unit_test(common_test
  SOURCES unit/se2_test.cpp unit/rng_test.cpp unit/sequence_test.cpp unit/lockstep_test.cpp
          unit/membership_test.cpp unit/point_index_test.cpp unit/scenario_test.cpp unit/viewpoint_pairer_test.cpp
          unit/pipeline_plan_test.cpp unit/local_map_delta_test.cpp unit/mcap_test.cpp)
target_link_libraries(common_test PRIVATE reloc::mcap)
reloc_unit_test(app_test SOURCES unit/app_test.cpp LIBS reloc::app)
reloc_unit_test(viz_test SOURCES unit/viz_scene_test.cpp LIBS reloc::viz)
reloc_unit_test(node_test SOURCES unit/convert_test.cpp unit/convert_estimate_test.cpp
          unit/dds_settings_test.cpp unit/qos_test.cpp unit/event_watchdog_test.cpp
          unit/latency_log_test.cpp unit/map_parts_test.cpp unit/sample_file_test.cpp
          unit/run_follower_test.cpp
          LIBS reloc::node)
reloc_unit_test(detector_test SOURCES unit/detector_test.cpp
  LIBS reloc::detector reloc::simulator)
reloc_unit_test(seif_test SOURCES unit/seif_test.cpp unit/local_mapper_test.cpp
  unit/joint_compatibility_test.cpp unit/seif_rigidity_test.cpp
  LIBS reloc::seif reloc::detector reloc::simulator)
reloc_unit_test(batch_reference_test SOURCES unit/batch_reference_test.cpp
  LIBS reloc::batch_reference)
reloc_unit_test(simulator_test
  SOURCES unit/world_test.cpp unit/trajectory_test.cpp unit/simulator_test.cpp
  LIBS reloc::simulator)
reloc_unit_test(dataset_test SOURCES unit/dataset_test.cpp unit/dataset_models_test.cpp
                LIBS reloc::dataset)
reloc_unit_test(pipeline_test SOURCES unit/pipeline_test.cpp LIBS reloc::pipeline)
reloc_unit_test(run_record_test SOURCES unit/run_record_test.cpp unit/run_collation_test.cpp
                LIBS reloc::evaluation)
reloc_unit_test(relocator_test
  SOURCES unit/relocator_test.cpp unit/relocator_geometry_test.cpp unit/relocator_index_test.cpp
          unit/relocator_preference_test.cpp
          unit/relocator_order_test.cpp unit/relocator_order_rule_test.cpp
          unit/relocator_bad_input_test.cpp unit/relocator_decision_test.cpp
  LIBS reloc::relocator reloc::pipeline)

# reloc-inject: a scripted fake sensor source for the bad-input integration tests.
reloc_executable(reloc_inject OUTPUT_NAME reloc-inject SOURCES tools/inject_main.cpp LIBS reloc::node)

find_package(Python3 REQUIRED COMPONENTS Interpreter)

# The layering (DESIGN.md): what the cores and in-process tools include and link (build.layering),
# and the check itself on made-up dependency logs (build.layering_check).
get_property(no_dds_targets GLOBAL PROPERTY RELOC_NO_DDS_TARGETS)
set(no_dds_executables)
foreach(target ${no_dds_targets})
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    list(APPEND no_dds_executables $<TARGET_FILE:${target}>)
  endif()
endforeach()
add_test(NAME build.layering
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/build/check_layering.py
                 --build ${CMAKE_BINARY_DIR} --forbid-dir ${CMAKE_BINARY_DIR}/generated/msg
                 --targets ${no_dds_targets} --executables ${no_dds_executables})
add_test(NAME build.layering_check
         COMMAND ${Python3_EXECUTABLE} -m unittest -v test_check_layering
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/build)
set_tests_properties(build.layering build.layering_check PROPERTIES LABELS build)
function(reloc_integration_test name script domain)
  add_test(NAME ${name}
           COMMAND ${Python3_EXECUTABLE} -m unittest -v ${script}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/integration)
  set_tests_properties(${name} PROPERTIES
    LABELS integration
    TIMEOUT 240
    ENVIRONMENT "RELOC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;RELOC_SOURCE_DIR=${PROJECT_SOURCE_DIR};RELOC_TEST_DOMAIN=${domain}")
endfunction()

reloc_integration_test(integration.simulator_lockstep test_simulator_lockstep 11)
reloc_integration_test(integration.simulator_cli test_simulator_cli 12)
reloc_integration_test(integration.shutdown test_shutdown 13)
reloc_integration_test(integration.detector_pipeline test_detector_pipeline 14)
reloc_integration_test(integration.detector_bad_input test_detector_bad_input 15)
reloc_integration_test(integration.seif_pipeline test_seif_pipeline 16)
reloc_integration_test(integration.seif_bad_input test_seif_bad_input 17)
reloc_integration_test(integration.relocator_pipeline test_relocator_pipeline 18)
reloc_integration_test(integration.relocator_bad_input test_relocator_bad_input 19)
reloc_integration_test(integration.two_layouts test_two_layouts 20)
reloc_integration_test(integration.dds_profiles test_dds_profiles 21)
reloc_integration_test(integration.multi_host test_multi_host 22)
reloc_integration_test(integration.paper_regime test_paper_regime 23)
reloc_integration_test(integration.compose test_compose 24)
reloc_integration_test(integration.faults test_faults 25)
reloc_integration_test(integration.soak test_soak 28)
reloc_integration_test(integration.sweep test_sweep 36)
reloc_integration_test(integration.throughput test_throughput 29)
reloc_integration_test(integration.swap test_swap 30)
reloc_integration_test(integration.dataset_player test_dataset_player 31)
reloc_integration_test(integration.recording test_recording 32)
reloc_integration_test(integration.security test_security 33)
reloc_integration_test(integration.malformed_samples test_malformed_samples 34)
reloc_integration_test(integration.flood test_flood 35)
reloc_integration_test(integration.dds_floor test_dds_floor 37)
# 38-45: scripts/bench-floor, from the dds_floor test's domain on
reloc_integration_test(integration.fleet test_fleet 46)
reloc_integration_test(integration.foxglove_bridge test_foxglove_bridge 47)
# The shutdown test counts shared-memory files; nothing else may create them meanwhile.
set_tests_properties(integration.shutdown PROPERTIES RUN_SERIAL TRUE)
# The soak run checks that no shared-memory segment is left: nothing else may make any meanwhile.
set_tests_properties(integration.soak PROPERTIES RUN_SERIAL TRUE)

add_subdirectory(fuzz)
