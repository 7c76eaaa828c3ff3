# reloc-plan: a pipeline description (pipelines/*.textproto) made into the processes to start.
reloc_executable(reloc_plan OUTPUT_NAME reloc-plan SOURCES src/main.cpp LIBS reloc::app)
reloc_no_dds(reloc_plan)
