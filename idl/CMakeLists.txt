# DDS topic types (fastddsgen) and the scenario schema (protoc), generated into the build tree.

set(RELOC_MSG_IDL
    Header.idl
    RunInfo.idl
    Odometry.idl
    Scan.idl
    GroundTruth.idl
    GlobalMap.idl
    Features.idl
    LocalMap.idl
    Estimate.idl
    Ack.idl
    Member.idl
    KeyframeRequest.idl)
set(msg_out ${CMAKE_BINARY_DIR}/generated/msg)
reloc_fastddsgen(msg_sources ${CMAKE_CURRENT_SOURCE_DIR} ${msg_out} ${RELOC_MSG_IDL})

add_library(reloc_msgs STATIC ${msg_sources})
add_library(reloc::msgs ALIAS reloc_msgs)
target_compile_features(reloc_msgs PUBLIC cxx_std_17)
set_target_properties(reloc_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code: included as a system directory so that our warnings do not apply to it.
target_include_directories(reloc_msgs SYSTEM PUBLIC ${msg_out})
target_link_libraries(reloc_msgs PUBLIC fastrtps fastcdr)

set(proto_out ${CMAKE_BINARY_DIR}/generated/proto)
file(MAKE_DIRECTORY ${proto_out})
add_library(reloc_config_proto STATIC scenario.proto pipeline.proto)
add_library(reloc::config_proto ALIAS reloc_config_proto)
protobuf_generate(TARGET reloc_config_proto LANGUAGE cpp PROTOC_OUT_DIR ${proto_out}
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(reloc_config_proto PUBLIC cxx_std_17)
target_include_directories(reloc_config_proto SYSTEM PUBLIC ${proto_out})
target_link_libraries(reloc_config_proto PUBLIC protobuf::libprotobuf)
