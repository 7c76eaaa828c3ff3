# foxglove-bridge: the pipeline's topics and the visualization channels over the Foxglove
# WebSocket protocol (websocketpp on Boost.Asio, nlohmann-json; Debian's).
find_package(websocketpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
add_library(reloc_foxglove_server src/ws_server.cpp)
reloc_target_defaults(reloc_foxglove_server)
target_include_directories(reloc_foxglove_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(reloc_foxglove_server PUBLIC Threads::Threads
  PRIVATE Boost::boost nlohmann_json::nlohmann_json spdlog::spdlog)
reloc_no_dds(reloc_foxglove_server)
reloc_executable(foxglove_bridge OUTPUT_NAME foxglove-bridge SOURCES src/main.cpp
                 LIBS reloc::node reloc_foxglove_server)
