# Engine (issue 6): W&F gas properties and isentropic steps, flow stations, pyCycle-format
# component maps, the cycle (balances, design/off-design round trip, limits, documents) (label
# unit); the pyCycle and 250-C20B validations (label validation; sources in
# tests/validation/pycycle_turboshaft and tests/validation/c20b); hector-engine through DDS
# (label integration, domain 41).
hector_gtest(engine_gas_test unit SOURCES gas_properties_test.cpp LIBS hector_engine_core)
hector_gtest(engine_map_test unit SOURCES component_map_test.cpp
             LIBS hector_engine_core nlohmann_json::nlohmann_json)

# Expressions over HECTOR_SOURCE_DIR (tests/support/test_paths.hpp), not a clone's absolute path,
# which would make these translation units miss ccache in every other clone.
set(hector_engine_files
  "HECTOR_C20B_FILE=(std::string(HECTOR_SOURCE_DIR) + \"/data/engines/allison-250-c20b.textproto\")"
  "HECTOR_PYCYCLE_FILE=(std::string(HECTOR_SOURCE_DIR) + \"/data/engines/pycycle-single-spool.textproto\")"
  "HECTOR_DATA_ENGINES_DIR=(std::string(HECTOR_SOURCE_DIR) + \"/data/engines\")")

hector_gtest(engine_cycle_test unit TIMEOUT 120 SOURCES engine_cycle_test.cpp
             LIBS hector_engine_config hector_engine_core)
target_compile_definitions(engine_cycle_test PRIVATE ${hector_engine_files})

hector_gtest(pycycle_turboshaft_validation_test validation TIMEOUT 120
             SOURCES ${PROJECT_SOURCE_DIR}/tests/validation/pycycle_turboshaft/pycycle_turboshaft_test.cpp
             LIBS hector_engine_config hector_engine_core)
target_compile_definitions(pycycle_turboshaft_validation_test PRIVATE ${hector_engine_files})

hector_gtest(c20b_engine_validation_test validation TIMEOUT 120
             SOURCES ${PROJECT_SOURCE_DIR}/tests/validation/c20b/c20b_engine_test.cpp
             LIBS hector_engine_config hector_engine_core)
target_compile_definitions(c20b_engine_validation_test PRIVATE ${hector_engine_files})

hector_gtest(engine_service_test integration DOMAIN 41 LOCK TIMEOUT 120
             SOURCES engine_service_test.cpp LIBS hector_dds nlohmann_json::nlohmann_json)
add_dependencies(engine_service_test hector-engine hector)

# Benchmark: run by hand (docs/benchmarks.md), never a ctest.
if(HECTOR_BUILD_BENCHMARKS)
add_executable(hector-engine-bench bench/engine_bench.cpp)
target_link_libraries(hector-engine-bench PRIVATE hector_engine_config hector_engine_core)
hector_target_warnings(hector-engine-bench)
target_compile_definitions(hector-engine-bench PRIVATE ${hector_engine_files})
endif()
