# `hector topic …`: the printer registry and rate statistics (unit), the verbs against the real
# services (integration, domain 21).
hector_gtest(type_registry_test unit SOURCES type_registry_test.cpp LIBS hector_dds)
hector_gtest(topic_test integration DOMAIN 21 LOCK TIMEOUT 90 SOURCES topic_test.cpp
             LIBS hector_dds nlohmann_json::nlohmann_json)
hector_gtest(discovery_server_test integration DOMAIN 19 LOCK TIMEOUT 120 SOURCES discovery_server_test.cpp
             LIBS nlohmann_json::nlohmann_json)
add_dependencies(discovery_server_test hector hector-trim hector-engine)

# Record/replay, topic bw and node info (issue 16 items 5 and 6): the record file and the echo
# truncation (unit), the verbs against hector-test-stream and hector-trim (integration, domains
# 60, 63, 64).
add_executable(hector-test-stream ${PROJECT_SOURCE_DIR}/tests/support/stream_writer.cpp)
target_include_directories(hector-test-stream PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(hector-test-stream PRIVATE hector_dds)
hector_target_warnings(hector-test-stream)
find_package(SQLite3 REQUIRED)
hector_gtest(record_file_test unit SOURCES record_file_test.cpp LIBS hector_record_file SQLite::SQLite3)
hector_gtest(record_test integration DOMAIN 60 LOCK TIMEOUT 180 SOURCES record_test.cpp
             LIBS hector_dds hector_record_file nlohmann_json::nlohmann_json)
add_dependencies(record_test hector hector-test-stream)
hector_gtest(bw_test integration DOMAIN 63 LOCK TIMEOUT 90 SOURCES bw_test.cpp
             LIBS hector_dds nlohmann_json::nlohmann_json)
add_dependencies(bw_test hector hector-test-stream)
hector_gtest(node_info_test integration DOMAIN 64 LOCK TIMEOUT 120 SOURCES node_info_test.cpp
             LIBS hector_dds nlohmann_json::nlohmann_json)
add_dependencies(node_info_test hector hector-trim)
