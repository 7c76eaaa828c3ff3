# recorder: every sample of a pipeline run to one recording file (reloc/node/recording.h).
reloc_executable(recorder OUTPUT_NAME recorder SOURCES src/main.cpp LIBS reloc::node)
