# detector-eval: runs the simulator and the detector cores in-process (no DDS) and measures the
# detector's precision and recall against ground truth, over seeds, moving-object counts and
# speeds, and detector parameters.
add_library(reloc_detector_eval src/detector_eval.cpp)
add_library(reloc::detector_eval ALIAS reloc_detector_eval)
reloc_target_defaults(reloc_detector_eval)
target_include_directories(reloc_detector_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(reloc_detector_eval PUBLIC reloc::pipeline reloc::detector reloc::eval)
reloc_no_dds(reloc_detector_eval detector_eval_main)

reloc_executable(detector_eval_main OUTPUT_NAME detector-eval
                 SOURCES src/main.cpp LIBS reloc::detector_eval reloc::app)
