# hector_dds: the only code that includes Fast DDS (architecture §2).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/builtin_qos.xml HECTOR_BUILTIN_QOS_XML)
configure_file(builtin_qos.cpp.in ${PROJECT_BINARY_DIR}/generated/dds/builtin_qos.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS builtin_qos.xml)

add_library(hector_dds STATIC
  src/convert.cpp
  src/log_routing.cpp
  src/profiles.cpp
  src/participant.cpp
  src/discovery_graph.cpp
  src/node_status_publisher.cpp
  src/shutdown.cpp
  src/work_queue.cpp
  src/service_main.cpp
  src/node_lister.cpp
  src/type_registry.cpp
  src/topic_monitor.cpp
  src/replica_set.cpp
  src/request_client_core.cpp
  src/target_filter.cpp
  src/model_store.cpp
  src/security.cpp
  ${PROJECT_BINARY_DIR}/generated/dds/builtin_qos.cpp)
target_include_directories(hector_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_dds PUBLIC hector_common hector_idl fastrtps fastcdr CLI11::CLI11
                                 nlohmann_json::nlohmann_json)
hector_target_warnings(hector_dds)
# Unity build (issue 18 item 5): every source parses the Fast DDS headers (~100k lines); batches
# of 6 parse them three times instead of seventeen.
set_target_properties(hector_dds PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
