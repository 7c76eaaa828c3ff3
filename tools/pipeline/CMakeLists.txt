# The in-process pipeline (simulator, detector, SEIF, relocators by function calls): the sweep's
# and the tests' way to run the same cores without DDS.
add_library(reloc_pipeline src/pipeline.cpp)
add_library(reloc::pipeline ALIAS reloc_pipeline)
reloc_target_defaults(reloc_pipeline)
target_include_directories(reloc_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_pipeline PUBLIC reloc::relocator reloc::simulator reloc::detector
  reloc::seif reloc::dataset)
reloc_no_dds(reloc_pipeline)
