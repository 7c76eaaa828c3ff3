# reloc::common: what every core shares (geometry, scenario, random streams, spatial index,
# sequence and lockstep bookkeeping). No DDS, no logging.
add_library(reloc_common
    src/rng.cpp
    src/scenario.cpp
    src/scenario_settings.cpp
    src/sequence.cpp
    src/lockstep.cpp
    src/point_index.cpp)
add_library(reloc::common ALIAS reloc_common)
reloc_target_defaults(reloc_common)
target_include_directories(reloc_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_common PUBLIC Eigen3::Eigen reloc::config_proto PRIVATE nanoflann::nanoflann)

# reloc::node: what every node (the thin DDS adapter around a core) shares: participant and typed
# endpoints, QoS presets, IDL conversions, CLI, logging and shutdown.
add_library(reloc_node
    src/node/participant.cpp
    src/node/qos.cpp
    src/node/endpoints.cpp
    src/node/convert.cpp
    src/node/map_parts.cpp
    src/node/ack_sender.cpp
    src/node/pairing_counters.cpp
    src/node/shutdown.cpp
    src/node/logging.cpp
    src/node/health.cpp
    src/node/sample_file.cpp
    src/node/recording.cpp
    src/node/lockstep_gate.cpp
    src/node/source_node.cpp
    src/node/source_cli.cpp
    src/node/cli.cpp)
add_library(reloc::node ALIAS reloc_node)
reloc_target_defaults(reloc_node)
target_include_directories(reloc_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(reloc_node PRIVATE
    RELOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(reloc_node PUBLIC reloc::common reloc::msgs spdlog::spdlog CLI11::CLI11
                                        Threads::Threads)

# Profiles and scenarios travel with the executables: build/share/reloc/ (see participant.h).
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

# reloc::eval: measurements against ground truth, for evaluation tools and tests only. No
# algorithm stage links it (DESIGN.md: only the evaluator and the recorder read ground truth).
add_library(reloc_eval src/detection_quality.cpp)
add_library(reloc::eval ALIAS reloc_eval)
reloc_target_defaults(reloc_eval)
target_include_directories(reloc_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_eval PUBLIC reloc::common)
