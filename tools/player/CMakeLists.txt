# player: a recording (tools/recorder) published back onto DDS from a chosen stage onward.
reloc_executable(player OUTPUT_NAME player SOURCES src/main.cpp LIBS reloc::node)
