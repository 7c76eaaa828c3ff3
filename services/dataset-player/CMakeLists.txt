# The dataset player: a recorded dataset (UTIAS MR.CLAM) as a sensor source on the simulator's
# topics. The core (readers, viewpoint cutting; no DDS) and the dataset-player executable.
add_library(reloc_dataset src/mrclam.cpp src/dataset_source.cpp src/sensor_model.cpp
                          src/odometry_model.cpp)
add_library(reloc::dataset ALIAS reloc_dataset)
reloc_target_defaults(reloc_dataset)
target_include_directories(reloc_dataset PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(reloc_dataset PRIVATE RELOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(reloc_dataset PUBLIC reloc::common)
reloc_no_dds(reloc_dataset)

reloc_executable(dataset_player OUTPUT_NAME dataset-player SOURCES src/main.cpp
                 LIBS reloc::dataset reloc::node)
