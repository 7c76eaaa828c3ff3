# The SEIF local mapper core (no DDS). Work in progress (issue 4): the filter; data association,
# the node and the seif executable follow.
add_library(reloc_seif src/info_matrix.cpp src/seif.cpp src/local_mapper.cpp)
add_library(reloc::seif ALIAS reloc_seif)
reloc_target_defaults(reloc_seif)
target_include_directories(reloc_seif PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reloc_seif PUBLIC reloc::common)
