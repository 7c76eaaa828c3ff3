# seif-eval: simulator, landmark detector and SEIF local mapper in-process (no DDS), scored against
# ground truth: association error rate, landmark RMS and robot error in the start frame, beside
# dead reckoning's, and (--batch) a batch least-squares reference on the same data.
add_library(reloc_batch_reference src/batch_reference.cpp)
add_library(reloc::batch_reference ALIAS reloc_batch_reference)
reloc_target_defaults(reloc_batch_reference)
target_include_directories(reloc_batch_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(reloc_batch_reference PUBLIC reloc::common)
reloc_no_dds(reloc_batch_reference seif_eval)

reloc_executable(seif_eval OUTPUT_NAME seif-eval SOURCES src/main.cpp src/seif_accuracy.cpp
                 LIBS reloc::batch_reference reloc::pipeline reloc::detector reloc::seif reloc::app)
