# `hector topic …`: the printer registry and rate statistics (unit), the verbs against the real
# services (integration, domain 21).
hector_gtest(type_registry_test unit SOURCES type_registry_test.cpp LIBS hector_dds)
hector_gtest(topic_test integration DOMAIN 21 LOCK TIMEOUT 90 SOURCES topic_test.cpp
             LIBS hector_dds nlohmann_json::nlohmann_json)
hector_gtest(discovery_server_test integration DOMAIN 19 LOCK TIMEOUT 120 SOURCES discovery_server_test.cpp
             LIBS nlohmann_json::nlohmann_json)
add_dependencies(discovery_server_test hector hector-trim hector-engine)
