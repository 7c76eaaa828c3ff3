# recording-convert: an older recording (.relocrec sample file) into MCAP (reloc/node/recording.h).
reloc_executable(recording_convert OUTPUT_NAME recording-convert SOURCES src/main.cpp
                 LIBS reloc::node)
