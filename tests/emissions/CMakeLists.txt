# Emissions core (issue 7, equilibrium part): NASA-9 thermo, reader errors and the equilibrium
# solver (label unit), the NASA CEA comparison (label validation) and the benchmark executable.
hector_gtest(thermo_test unit SOURCES thermo_test.cpp LIBS hector_emissions_core)
hector_gtest(equilibrium_test unit SOURCES equilibrium_test.cpp LIBS hector_emissions_core)
hector_gtest(cea_equilibrium_test validation TIMEOUT 120
             SOURCES ${PROJECT_SOURCE_DIR}/tests/validation/cea_equilibrium/cea_equilibrium_test.cpp
             LIBS hector_emissions_core)
hector_gtest(cli_equilibrium_test unit SOURCES cli_equilibrium_test.cpp
             LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_equilibrium_test hector)

# Benchmark (run by hand, numbers in docs/benchmarks.md; never a ctest).
add_executable(hector-equilibrium-bench ${PROJECT_SOURCE_DIR}/tests/bench/equilibrium_bench.cpp)
target_link_libraries(hector-equilibrium-bench PRIVATE hector_emissions_core)
target_compile_definitions(hector-equilibrium-bench PRIVATE HECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hector_target_warnings(hector-equilibrium-bench)
