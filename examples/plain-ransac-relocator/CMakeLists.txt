# A user-written relocator on the pipeline's topics (docs/swapping.md).
reloc_executable(plain_ransac_relocator OUTPUT_NAME plain-ransac-relocator SOURCES main.cpp
                 LIBS reloc::relocator_node)
