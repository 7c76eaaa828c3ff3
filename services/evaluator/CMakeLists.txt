# The evaluator: ground truth paired with every relocator's estimate. The core (no DDS) is shared
# with reloc-eval; the node subscribes to the pipeline.
add_library(reloc_evaluation src/run_record.cpp src/run_report.cpp src/run_collation.cpp)
add_library(reloc::evaluation ALIAS reloc_evaluation)
reloc_target_defaults(reloc_evaluation)
target_include_directories(reloc_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_evaluation PUBLIC reloc::common PRIVATE fmt::fmt)
reloc_no_dds(reloc_evaluation)

add_library(reloc_evaluator_node src/evaluator_node.cpp src/record_journal.cpp)
add_library(reloc::evaluator_node ALIAS reloc_evaluator_node)
reloc_target_defaults(reloc_evaluator_node)
target_link_libraries(reloc_evaluator_node PUBLIC reloc::evaluation
  reloc::node)

reloc_executable(evaluator_main OUTPUT_NAME evaluator SOURCES src/main.cpp
                 LIBS reloc::evaluator_node)
