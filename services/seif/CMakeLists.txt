# The SEIF local mapper core (no DDS): the filter, joint-compatibility data association, the
# local mapper; then the node and the seif executable.
add_library(reloc_seif src/info_matrix.cpp src/seif.cpp src/joint_compatibility.cpp
  src/landmark_record.cpp src/local_mapper.cpp src/landmark_book.cpp src/candidates.cpp
  src/rigidity.cpp)
add_library(reloc::seif ALIAS reloc_seif)
reloc_target_defaults(reloc_seif)
target_include_directories(reloc_seif PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_seif PUBLIC reloc::common)
reloc_no_dds(reloc_seif)

add_library(reloc_seif_node src/seif_node.cpp)
add_library(reloc::seif_node ALIAS reloc_seif_node)
reloc_target_defaults(reloc_seif_node)
target_link_libraries(reloc_seif_node PUBLIC reloc::seif reloc::node)

reloc_executable(seif_main OUTPUT_NAME seif SOURCES src/main.cpp LIBS reloc::seif_node)
