# topic-monitor: a live subscriber to the sensor topics that prints progress, acknowledges
# viewpoints for lockstep, and summarises what arrived (used by scripts/demo and the tests).
reloc_executable(topic_monitor OUTPUT_NAME topic-monitor
                 SOURCES src/main.cpp src/monitor.cpp LIBS reloc::node reloc::eval)
target_include_directories(topic_monitor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
