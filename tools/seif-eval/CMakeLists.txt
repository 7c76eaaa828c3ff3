# seif-eval: simulator, landmark detector and SEIF local mapper in-process (no DDS), scored against
# ground truth: association error rate, landmark RMS and robot error in the start frame, beside
# dead reckoning's.
reloc_executable(seif_eval OUTPUT_NAME seif-eval SOURCES src/main.cpp
                 LIBS reloc::simulator reloc::detector reloc::seif reloc::node)
