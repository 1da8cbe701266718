# Trim core (issue 5). Unit tests (label unit) and the Bo 105 validation against flight test,
# Helisim and CR-3144 (label validation; sources in tests/validation/bo105_trim). No DDS.
# The data files' definitions are expressions over HECTOR_SOURCE_DIR (tests/support/test_paths.hpp),
# not a clone's absolute path, which would make these translation units miss ccache in every clone.
hector_gtest(trim_test unit SOURCES trim_test.cpp LIBS hector_trim_config hector_trim_core)
target_compile_definitions(trim_test PRIVATE "HECTOR_BO105_FILE=(std::string(HECTOR_SOURCE_DIR) + \"/data/aircraft/bo105.textproto\")")

set(bo105_dir ${PROJECT_SOURCE_DIR}/tests/validation/bo105_trim)
hector_gtest(bo105_trim_validation_test validation TIMEOUT 300
             SOURCES ${bo105_dir}/bo105_trim_test.cpp
             LIBS hector_trim_config hector_trim_core hector_validation_support)
target_compile_definitions(bo105_trim_validation_test PRIVATE
  "HECTOR_BO105_FILE=(std::string(HECTOR_SOURCE_DIR) + \"/data/aircraft/bo105.textproto\")"
  "HECTOR_BO105_TRIM_CSV=(std::string(HECTOR_SOURCE_DIR) + \"/tests/validation/bo105_trim/trim_vs_speed.csv\")")

# `hector trim calibrate` (the Δf calibration on the flight manual's fuel flow).
hector_gtest(cli_trim_calibrate_test unit TIMEOUT 120 SOURCES cli_trim_calibrate_test.cpp)
add_dependencies(cli_trim_calibrate_test hector)

# Benchmark: run by hand (docs/benchmarks.md), never a ctest.
if(HECTOR_BUILD_BENCHMARKS)
add_executable(hector-trim-bench bench/trim_bench.cpp)
target_link_libraries(hector-trim-bench PRIVATE hector_trim_config hector_trim_core)
hector_target_warnings(hector-trim-bench)
target_compile_definitions(hector-trim-bench PRIVATE
  "HECTOR_BO105_FILE=(std::string(HECTOR_SOURCE_DIR) + \"/data/aircraft/bo105.textproto\")")
endif()

# Hover power and the flight manual's IGE hover fuel flow (issue 13 item 7): trim → engine model,
# so it links the engine core as well (label validation).
hector_gtest(bo105_hover_validation_test validation TIMEOUT 120
             SOURCES ${bo105_dir}/bo105_hover_test.cpp
             LIBS hector_trim_config hector_trim_core hector_engine_config hector_engine_core
                  hector_validation_support)
target_compile_definitions(bo105_hover_validation_test PRIVATE
  "HECTOR_BO105_FILE=(std::string(HECTOR_SOURCE_DIR) + \"/data/aircraft/bo105.textproto\")"
  "HECTOR_C20B_FILE=(std::string(HECTOR_SOURCE_DIR) + \"/data/engines/allison-250-c20b.textproto\")")
