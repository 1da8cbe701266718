# DDS topic types (modules hector::v1 and hector::v2), generated at build time, and the interface hash.
set(HECTOR_IDL_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/hector_common.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/node_status.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/trim_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/engine_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/emissions_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/orchestrator_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/job_msgs.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HECTOR_IDL_FILES})

hector_interface_hash(HECTOR_INTERFACE_HASH ${HECTOR_IDL_FILES})
set(HECTOR_INTERFACE_HASH ${HECTOR_INTERFACE_HASH} PARENT_SCOPE)
message(STATUS "hector interface hash: ${HECTOR_INTERFACE_HASH}")
file(WRITE ${PROJECT_BINARY_DIR}/generated/INTERFACE_LOCK.current
     "interface_hash ${HECTOR_INTERFACE_HASH}\n${HECTOR_INTERFACE_HASH_LINES}")

hector_add_idl_library(hector_idl ${HECTOR_IDL_FILES})

# `cmake --build build --target update-interface-lock` after a deliberate IDL change.
add_custom_target(update-interface-lock
  COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_BINARY_DIR}/generated/INTERFACE_LOCK.current
          ${CMAKE_CURRENT_SOURCE_DIR}/INTERFACE_LOCK
  COMMENT "Writing idl/INTERFACE_LOCK (a deliberate interface change: update docs/topics.md too)")

# Protobuf schema of the model and mission documents.
set(HECTOR_PROTO_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/proto/document.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/proto/mission.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/proto/aircraft.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/proto/engine.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/proto/combustor.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/proto/study.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/proto/bundle.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/proto/result.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/hector/proto/launch.proto)
add_library(hector_proto STATIC)
set(proto_out ${PROJECT_BINARY_DIR}/generated/proto)
file(MAKE_DIRECTORY ${proto_out})
protobuf_generate(TARGET hector_proto LANGUAGE cpp PROTOS ${HECTOR_PROTO_FILES}
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${proto_out})
target_include_directories(hector_proto SYSTEM PUBLIC ${proto_out})
target_link_libraries(hector_proto PUBLIC protobuf::libprotobuf)
hector_generated_flags(hector_proto)
