# Emissions core (issue 7, equilibrium part): NASA-9 thermo, reader errors and the equilibrium
# solver (label unit), the NASA CEA comparison (label validation) and the benchmark executable.
hector_gtest(thermo_test unit SOURCES thermo_test.cpp LIBS hector_emissions_core)
hector_gtest(equilibrium_test unit SOURCES equilibrium_test.cpp LIBS hector_emissions_core)
hector_gtest(nox_kinetics_test unit SOURCES nox_kinetics_test.cpp LIBS hector_emissions_core)
hector_gtest(reactor_chain_test unit SOURCES reactor_chain_test.cpp LIBS hector_emissions_config)
hector_gtest(cea_equilibrium_test validation TIMEOUT 120
             SOURCES ${PROJECT_SOURCE_DIR}/tests/validation/cea_equilibrium/cea_equilibrium_test.cpp
             LIBS hector_emissions_core hector_validation_support)
hector_gtest(nox_vs_power_test validation TIMEOUT 300
             SOURCES ${PROJECT_SOURCE_DIR}/tests/validation/nox_vs_power/nox_vs_power_test.cpp
             LIBS hector_emissions_config hector_engine_config hector_engine_core)
hector_gtest(cli_equilibrium_test unit SOURCES cli_equilibrium_test.cpp
             LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_equilibrium_test hector)
hector_gtest(cli_emissions_test unit SOURCES cli_emissions_test.cpp
             LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_emissions_test hector)

# Benchmark (run by hand, numbers in docs/benchmarks.md; never a ctest).
if(HECTOR_BUILD_BENCHMARKS)
add_executable(hector-equilibrium-bench ${PROJECT_SOURCE_DIR}/tests/bench/equilibrium_bench.cpp)
target_link_libraries(hector-equilibrium-bench PRIVATE hector_emissions_core)
target_compile_definitions(hector-equilibrium-bench PRIVATE HECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hector_target_warnings(hector-equilibrium-bench)
endif()

# NOx kinetics, reactor chain and the combustor documents (issue 7, kinetics part).
# The emissions service over loopback DDS (domain 42, a unique namespace per run).
hector_gtest(emissions_service_test integration DOMAIN 42 LOCK TIMEOUT 120
             SOURCES emissions_service_test.cpp
             LIBS hector_dds hector_emissions_config nlohmann_json::nlohmann_json)
add_dependencies(emissions_service_test hector-emissions hector)

# Chain benchmark (run by hand, numbers in docs/benchmarks.md; never a ctest).
if(HECTOR_BUILD_BENCHMARKS)
add_executable(hector-emissions-bench bench/emissions_chain_bench.cpp)
target_link_libraries(hector-emissions-bench PRIVATE hector_emissions_config)
target_compile_definitions(hector-emissions-bench PRIVATE HECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hector_target_warnings(hector-emissions-bench)
endif()
