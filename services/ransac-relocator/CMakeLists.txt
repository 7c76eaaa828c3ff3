# The ransac-relocator: incremental RANSAC core (no DDS), its node and executable.
add_library(reloc_relocator src/landmark_grid.cpp src/triangle_index.cpp src/triangle_hash.cpp
  src/rigid_fit.cpp src/incremental_ransac.cpp src/generation.cpp src/scoring.cpp src/preference.cpp
  src/decision.cpp src/order_rule.cpp src/order_hybrid.cpp src/order_depth_first.cpp
  src/order_breadth_first.cpp src/order_exhaustive.cpp)
add_library(reloc::relocator ALIAS reloc_relocator)
reloc_target_defaults(reloc_relocator)
target_include_directories(reloc_relocator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_relocator PUBLIC reloc::common)
reloc_no_dds(reloc_relocator)

add_library(reloc_relocator_node src/relocator_node.cpp)
add_library(reloc::relocator_node ALIAS reloc_relocator_node)
reloc_target_defaults(reloc_relocator_node)
target_link_libraries(reloc_relocator_node PUBLIC reloc::relocator reloc::node)

reloc_executable(ransac_relocator_main OUTPUT_NAME ransac-relocator SOURCES src/main.cpp
                 LIBS reloc::relocator_node)
