# The landmark detector core (no DDS), its node, and the landmark-detector executable.
add_library(reloc_detector src/track.cpp src/detector.cpp)
add_library(reloc::detector ALIAS reloc_detector)
reloc_target_defaults(reloc_detector)
target_include_directories(reloc_detector PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_detector PUBLIC reloc::common)
reloc_no_dds(reloc_detector)

add_library(reloc_detector_node src/detector_node.cpp src/detector_cli.cpp)
add_library(reloc::detector_node ALIAS reloc_detector_node)
reloc_target_defaults(reloc_detector_node)
target_link_libraries(reloc_detector_node PUBLIC reloc::detector reloc::node)

reloc_executable(landmark_detector OUTPUT_NAME landmark-detector
                 SOURCES src/main.cpp LIBS reloc::detector_node)
