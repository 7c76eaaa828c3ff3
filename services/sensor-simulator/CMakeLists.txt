# The simulator core (no DDS), the node that publishes it, and the sensor-simulator executable.
add_library(reloc_simulator
    src/world.cpp
    src/trajectory.cpp
    src/simulator.cpp)
add_library(reloc::simulator ALIAS reloc_simulator)
reloc_target_defaults(reloc_simulator)
target_include_directories(reloc_simulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_simulator PUBLIC reloc::common)
reloc_no_dds(reloc_simulator)

add_library(reloc_simulator_node
    src/simulator_node.cpp
    src/describe.cpp)
add_library(reloc::simulator_node ALIAS reloc_simulator_node)
reloc_target_defaults(reloc_simulator_node)
target_link_libraries(reloc_simulator_node PUBLIC reloc::simulator reloc::node)

reloc_executable(sensor_simulator OUTPUT_NAME sensor-simulator
                 SOURCES src/main.cpp LIBS reloc::simulator_node)
