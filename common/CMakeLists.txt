# reloc::common: what every core shares (geometry, scenario, random streams, spatial index,
# sequence and lockstep bookkeeping). No DDS, no logging.
add_library(reloc_common
    src/rng.cpp
    src/estimate.cpp
    src/scenario.cpp
    src/scenario_settings.cpp
    src/scenario_validation.cpp
    src/sensor_model.cpp
    src/text_proto.cpp
    src/pipeline_plan.cpp
    src/sequence.cpp
    src/lockstep.cpp
    src/membership.cpp
    src/point_index.cpp
    src/local_map_delta.cpp)
add_library(reloc::common ALIAS reloc_common)
reloc_target_defaults(reloc_common)
target_include_directories(reloc_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_common PUBLIC Eigen3::Eigen reloc::config_proto PRIVATE nanoflann::nanoflann)
reloc_no_dds(reloc_common)

# reloc::mcap: MCAP files (reloc/common/mcap.h), the recordings' format. No DDS.
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
add_library(reloc_mcap src/mcap_writer.cpp src/mcap_reader.cpp)
add_library(reloc::mcap ALIAS reloc_mcap)
reloc_target_defaults(reloc_mcap)
target_include_directories(reloc_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_mcap PRIVATE ZLIB::ZLIB PkgConfig::ZSTD)
reloc_no_dds(reloc_mcap)

# reloc::viz: a run in Foxglove's message schemas (reloc/viz/scene.h). No DDS.
add_library(reloc_viz src/viz_scene.cpp)
add_library(reloc::viz ALIAS reloc_viz)
reloc_target_defaults(reloc_viz)
target_include_directories(reloc_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_viz PUBLIC reloc::common reloc::foxglove_proto)
reloc_no_dds(reloc_viz)

# reloc::app: what every executable shares, DDS or not: the command line (exit codes, RunMain,
# --scenario and --set), logging, the project's shipped files. The in-process tools link this and
# no DDS.
add_library(reloc_app app/src/cli.cpp app/src/logging.cpp app/src/project_files.cpp)
add_library(reloc::app ALIAS reloc_app)
reloc_target_defaults(reloc_app)
target_include_directories(reloc_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_compile_definitions(reloc_app PRIVATE RELOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(reloc_app PUBLIC reloc::common spdlog::spdlog CLI11::CLI11)
reloc_no_dds(reloc_app)

# reloc::node: what every node (the thin DDS adapter around a core) shares: participant and typed
# endpoints, QoS presets, IDL conversions, DDS options, health and shutdown. Its headers are in
# their own folder (node/include), which no core target sees.
add_library(reloc_node
    node/src/participant.cpp
    node/src/event_watchdog.cpp
    node/src/qos.cpp
    node/src/endpoints.cpp
    node/src/convert.cpp
    node/src/map_parts.cpp
    node/src/ack_sender.cpp
    node/src/instance_group.cpp
    node/src/keyframe_request.cpp
    node/src/pairing_counters.cpp
    node/src/shutdown.cpp
    node/src/health.cpp
    node/src/sample_file.cpp
    node/src/recording.cpp
    node/src/idl_schema.cpp
    node/src/live_scene.cpp
    node/src/lockstep_gate.cpp
    node/src/source_node.cpp
    node/src/source_cli.cpp
    node/src/relocator_stage.cpp
    node/src/stage_loop.cpp
    node/src/collector.cpp
    node/src/cli.cpp)
add_library(reloc::node ALIAS reloc_node)
reloc_target_defaults(reloc_node)
target_include_directories(reloc_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node/include)
target_link_libraries(reloc_node PUBLIC reloc::app reloc::msgs reloc::mcap reloc::viz Threads::Threads)

# Profiles, scenarios and pipelines travel with the executables: build/share/reloc/
# (FindProjectFile, reloc/app/project_files.h).
file(GLOB profile_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/profiles/*.xml)
foreach(file ${profile_files})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${CMAKE_BINARY_DIR}/share/reloc/dds/${name} COPYONLY)
endforeach()
file(GLOB scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.textproto)
foreach(file ${scenario_files})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${CMAKE_BINARY_DIR}/share/reloc/scenarios/${name} COPYONLY)
endforeach()
file(GLOB pipeline_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/pipelines/*.textproto)
foreach(file ${pipeline_files})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${CMAKE_BINARY_DIR}/share/reloc/pipelines/${name} COPYONLY)
endforeach()

# reloc::eval: measurements against ground truth, for evaluation tools and tests only. No
# algorithm stage links it (DESIGN.md: only the evaluator and the recorder read ground truth).
add_library(reloc_eval src/detection_quality.cpp)
add_library(reloc::eval ALIAS reloc_eval)
reloc_target_defaults(reloc_eval)
target_include_directories(reloc_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_eval PUBLIC reloc::common)
reloc_no_dds(reloc_eval)
