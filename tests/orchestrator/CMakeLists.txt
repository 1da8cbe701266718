# Orchestrator core (mission loop against fake ports) and the result writer (issue 8). Label unit:
# no DDS, no services.
hector_gtest(mission_runner_test unit SOURCES mission_runner_test.cpp
             LIBS hector_mission_core hector_mission_config)
hector_gtest(mission_report_test unit SOURCES report_test.cpp
             LIBS hector_mission_report nlohmann_json::nlohmann_json)

# The loop on the real cores through the in-process ports (no DDS participant): dt convergence and
# schedule agreement on PATM.
if(TARGET hector_mission_job)
  hector_gtest(real_mission_test unit TIMEOUT 600 SOURCES real_mission_test.cpp
               LIBS hector_mission_job)
endif()

# Benchmark: the loop's own cost against synchronous fakes (run by hand, never a ctest).
if(HECTOR_BUILD_BENCHMARKS)
add_executable(hector-mission-loop-bench mission_loop_bench.cpp)
target_link_libraries(hector-mission-loop-bench PRIVATE hector_mission_core hector_mission_config
                      hector_mission_report)
target_include_directories(hector-mission-loop-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(hector-mission-loop-bench PRIVATE HECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hector_target_warnings(hector-mission-loop-bench)
endif()

# Level-flight fuel flow against the Bo 105 flight manual through the trim -> engine chain
# (methodology §2.3; tests/validation/bo105_fuel_flow).
if(TARGET hector_mission_job)
  hector_gtest(bo105_fuel_flow_validation_test validation TIMEOUT 300
               SOURCES ${PROJECT_SOURCE_DIR}/tests/validation/bo105_fuel_flow/rfm_fuel_flow_test.cpp
               LIBS hector_mission_job hector_validation_support)
endif()

# Performance charts of the Bo 105 on the real models (issue 14; tests/validation/bo105_performance).
if(TARGET hector_mission_job)
  hector_gtest(bo105_performance_validation_test validation TIMEOUT 600
               SOURCES ${PROJECT_SOURCE_DIR}/tests/validation/bo105_performance/bo105_performance_test.cpp
               LIBS hector_mission_job hector_validation_support)
endif()

# The performance curve's searches (issue 14) against fake ports with an analytic power curve.
hector_gtest(performance_test unit SOURCES performance_test.cpp LIBS hector_mission_core)
hector_gtest(cli_performance_test unit TIMEOUT 120 SOURCES cli_performance_test.cpp
             LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_performance_test hector)

# The payload-range study (issue 14 item 3) against fake ports with an analytic fuel flow.
hector_gtest(payload_range_test unit SOURCES payload_range_test.cpp LIBS hector_mission_core)
hector_gtest(cli_payload_range_test unit TIMEOUT 60 SOURCES cli_payload_range_test.cpp)
add_dependencies(cli_payload_range_test hector)
# The study on the real models (tests/validation/payload_range): the corners of both mass models
# and one point's mission re-run by `hector run`.
hector_gtest(payload_range_validation_test validation TIMEOUT 900
             SOURCES ${PROJECT_SOURCE_DIR}/tests/validation/payload_range/payload_range_validation_test.cpp
             LIBS nlohmann_json::nlohmann_json)
add_dependencies(payload_range_validation_test hector)
# The mission document writer (the study's missions) against the loader.
hector_gtest(mission_writer_test unit SOURCES mission_writer_test.cpp LIBS hector_mission_config)

# The durable job store (issue 15 item 2): state machine, round trip, recovery, retention, a store
# written by a killed process.
hector_gtest(job_store_test unit SOURCES job_store_test.cpp LIBS hector_job_store)
