# Test suite: labels unit | integration | validation (architecture §4).
find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

set(HECTOR_TEST_PID_DIR ${PROJECT_BINARY_DIR}/test-pids)
file(MAKE_DIRECTORY ${HECTOR_TEST_PID_DIR})

# The source tree's path reaches the tests through one function (support/test_paths.hpp), and the
# binary and pid directories are private to the support library: absolute paths of a clone in the
# compile definitions of every test made those translation units miss ccache in another clone.
add_library(hector_test_source_dir STATIC support/source_dir.cpp)
target_compile_definitions(hector_test_source_dir
  PRIVATE HECTOR_TEST_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
  INTERFACE "HECTOR_SOURCE_DIR=hector_test_source_dir()")
target_compile_options(hector_test_source_dir
  INTERFACE -include ${CMAKE_CURRENT_SOURCE_DIR}/support/test_paths.hpp)
hector_target_warnings(hector_test_source_dir)

add_library(hector_test_support STATIC support/process.cpp support/include_checker.cpp)
target_include_directories(hector_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(hector_test_support PUBLIC hector_test_source_dir)
target_compile_definitions(hector_test_support PRIVATE
  HECTOR_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HECTOR_TEST_PID_DIR_DEFAULT="${HECTOR_TEST_PID_DIR}")
hector_target_warnings(hector_test_support)

# Clean-up fixture: kills every recorded child process group and removes stale shm files.
add_test(NAME fixture.dds_cleanup
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/cleanup.sh ${HECTOR_TEST_PID_DIR})
set_tests_properties(fixture.dds_cleanup PROPERTIES FIXTURES_CLEANUP dds LABELS "integration")
add_test(NAME fixture.dds_setup COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/clean_shm.sh)
set_tests_properties(fixture.dds_setup PROPERTIES FIXTURES_SETUP dds LABELS "integration")

# ctest's per-test limits grow by HECTOR_TEST_TIMEOUT_SCALE: the sanitizer builds run the same
# tests several times slower (tests/sanitize/run_sanitize.sh, `make sanitize`). Default 1, 5 with
# HECTOR_SANITIZE. hector_gtest scales its TIMEOUT; hector_scale_test_timeouts() scales every test of
# the calling directory added with add_test (call it after them).
if(HECTOR_SANITIZE)
  set(HECTOR_TEST_TIMEOUT_SCALE 5 CACHE STRING "Multiplier of the ctest TIMEOUT of every test")
else()
  set(HECTOR_TEST_TIMEOUT_SCALE 1 CACHE STRING "Multiplier of the ctest TIMEOUT of every test")
endif()
function(hector_scale_test_timeouts)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS tests)
    get_test_property(${t} TIMEOUT seconds)
    if(seconds)
      math(EXPR seconds "${seconds} * ${HECTOR_TEST_TIMEOUT_SCALE}")
      set_tests_properties(${t} PROPERTIES TIMEOUT ${seconds})
    endif()
  endforeach()
endfunction()

# Multi-process tests (LOCK below) hold one slot of the ctest resource `dds_processes`; `make test`
# passes the resource spec written here (HECTOR_TEST_DDS_SLOTS slots, default 2), so at most that
# many run at once, beside the single-process tests. They wait on discovery, leases and replies far
# more than they compute (the first three measured: 46 s wall, 3 s of CPU), so two at once on 2
# cores cost no test its margins (issue 18 item 5: most of `make test` was these tests one by one).
# A plain `ctest` without --resource-spec-file ignores the groups (runs them as -j allows).
set(HECTOR_TEST_DDS_SLOTS 2 CACHE STRING "Multi-process tests make test runs at once")
file(WRITE ${PROJECT_BINARY_DIR}/ctest-resources.json
     "{\"version\": {\"major\": 1, \"minor\": 0}, \"local\": [{\"dds_processes\": [{\"id\": \"0\", \"slots\": ${HECTOR_TEST_DDS_SLOTS}}]}]}\n")

# hector_gtest(NAME LABEL [DOMAIN N] [LOCK] [SERIAL] SOURCES... LIBS...)
# Integration tests get a DDS domain of their own (1..99), the pid directory, a cleared Fast DDS
# environment and the dds fixtures; LOCK bounds how many multi-process tests run at once (above); SERIAL runs
# the tests alone (RUN_SERIAL), for wall-clock bounds of the services that unrelated CPU-bound
# tests running beside them would otherwise eat into.
function(hector_gtest name label)
  cmake_parse_arguments(T "LOCK;SERIAL" "DOMAIN;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE hector_test_support ${T_LIBS} GTest::gtest GTest::gtest_main)
  hector_target_warnings(${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 60)
  endif()
  math(EXPR T_TIMEOUT "${T_TIMEOUT} * ${HECTOR_TEST_TIMEOUT_SCALE}")
  # Compiled in rather than set through ENVIRONMENT (lists do not survive gtest_discover_tests);
  # HECTOR_TEST_DOMAIN / HECTOR_TEST_PID_DIR in the environment still override them.
  if(T_DOMAIN)
    target_compile_definitions(${name} PRIVATE HECTOR_TEST_DOMAIN_DEFAULT=${T_DOMAIN})
  endif()
  set(props LABELS ${label} TIMEOUT ${T_TIMEOUT})
  if(label STREQUAL "integration")
    list(APPEND props FIXTURES_REQUIRED dds)
  endif()
  if(T_LOCK)
    list(APPEND props RESOURCE_GROUPS dds_processes:1)
  endif()
  if(T_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${label}." DISCOVERY_TIMEOUT 30 PROPERTIES ${props})
endfunction()

hector_gtest(status_convert_test unit SOURCES unit/status_convert_test.cpp LIBS hector_dds)
hector_gtest(type_support_test unit SOURCES unit/type_support_test.cpp LIBS hector_dds)
hector_gtest(interface_lock_test unit SOURCES unit/interface_lock_test.cpp LIBS hector_common)
hector_gtest(profiles_test unit SOURCES unit/profiles_test.cpp LIBS hector_dds)
hector_gtest(config_errors_test unit SOURCES unit/config_errors_test.cpp LIBS hector_config)
hector_gtest(launch_plan_test unit SOURCES unit/launch_plan_test.cpp LIBS hector_config)
# Issue 17: the bad-input table (request adapters and the model commands in-process).
hector_gtest(bad_input_test unit TIMEOUT 240 SOURCES robustness/bad_input_test.cpp
             LIBS hector_trim_node hector_trim_config hector_engine_node hector_engine_config
                  hector_emissions_node hector_emissions_config)
# Issue 18 item 2: the compute pool of `--threads N` and the batch solvers' bit-identity under it.
hector_gtest(compute_threads_test unit TIMEOUT 120 SOURCES unit/compute_threads_test.cpp
             LIBS hector_dds hector_trim_node hector_trim_config hector_engine_node hector_engine_config
                  hector_emissions_node hector_emissions_config)
hector_gtest(dependency_rule_test unit SOURCES unit/dependency_rule_test.cpp)
hector_gtest(cli_validate_test unit SOURCES unit/cli_validate_test.cpp)
hector_gtest(foca_test unit SOURCES unit/foca_test.cpp LIBS hector_common)
hector_gtest(vne_test unit SOURCES unit/vne_test.cpp LIBS hector_common)
hector_gtest(services_test integration DOMAIN 11 LOCK SERIAL TIMEOUT 90
             SOURCES integration/services_test.cpp LIBS hector_dds nlohmann_json::nlohmann_json)

# Test-only echo service (not installed) and the request/reply runtime tests.
add_executable(hector-test-echo support/echo_service.cpp)
target_link_libraries(hector-test-echo PRIVATE hector_dds)
hector_target_warnings(hector-test-echo)
hector_gtest(rpc_test integration DOMAIN 12 LOCK TIMEOUT 120
             SOURCES integration/rpc_test.cpp LIBS hector_dds)
add_dependencies(rpc_test hector-test-echo)

hector_gtest(node_clock_skew_test integration DOMAIN 20 TIMEOUT 60
             SOURCES integration/node_clock_skew_test.cpp LIBS hector_dds)
hector_gtest(trim_service_test integration DOMAIN 13 LOCK TIMEOUT 120
             SOURCES integration/trim_service_test.cpp LIBS hector_dds nlohmann_json::nlohmann_json)
add_dependencies(trim_service_test hector-trim hector)

# DDS Security (issue 16 item 4): security init, roles on a secure bus, encryption on the wire
# between two network namespaces (needs root, which CI has; fails saying so otherwise). SERIAL:
# SecureBus.Roles runs the hector CLI's fixed discovery windows (2 s for the roles to be ready),
# which the handshakes of a secure bus overrun when other multi-process tests share the cores.
hector_gtest(security_test integration DOMAIN 65 LOCK SERIAL TIMEOUT 600
             SOURCES integration/security_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(security_test hector hector-trim hector-engine hector-emissions hector-orchestrator)

# Benchmarks: separate executables, run by hand or by `make bench` (docs/benchmarks.md), never a
# ctest. hector-model-bench: every model's per-evaluation cost, timed and under callgrind.
if(HECTOR_BUILD_BENCHMARKS)
add_executable(hector-model-bench bench/model_bench.cpp)
target_link_libraries(hector-model-bench PRIVATE hector_trim_config hector_trim_core
  hector_engine_config hector_engine_core hector_emissions_config hector_emissions_core)
target_compile_definitions(hector-model-bench PRIVATE HECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Callgrind's client requests (valgrind/callgrind.h, package valgrind: install-deps.sh --bench);
# without them --callgrind is refused and the timings still run.
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h HECTOR_HAVE_CALLGRIND)
if(HECTOR_HAVE_CALLGRIND)
  target_compile_definitions(hector-model-bench PRIVATE HECTOR_HAVE_CALLGRIND=1)
endif()
hector_target_warnings(hector-model-bench)
add_executable(hector-rpc-bench bench/rpc_bench.cpp)
target_link_libraries(hector-rpc-bench PRIVATE hector_test_support hector_dds)
hector_target_warnings(hector-rpc-bench)
add_dependencies(hector-rpc-bench hector-test-echo)
add_executable(hector-job-bench bench/job_bench.cpp)
target_link_libraries(hector-job-bench PRIVATE hector_test_support hector_job_client hector_mission_job)
hector_target_warnings(hector-job-bench)
add_dependencies(hector-job-bench hector hector-trim hector-engine hector-emissions hector-orchestrator)
# A replica SIGKILLed and restarted under its instance name, seen from a RequestClient (what the
# soak found; docs/benchmarks.md "Soak with kills").
add_executable(hector-restart-repro soak/restart_repro.cpp)
target_link_libraries(hector-restart-repro PRIVATE hector_test_support hector_dds)
hector_target_warnings(hector-restart-repro)
add_dependencies(hector-restart-repro hector-test-echo)
endif()

# The soak (issue 17 item 5): jobs through the job server while replicas and the orchestrator are
# killed and restarted. Run by `make soak` (tests/soak/soak.cpp), never a ctest. Not in the default
# build (issue 18 item 5: its one source costs ~30-60 s): `make soak` builds the target by name.
add_executable(hector-soak EXCLUDE_FROM_ALL soak/soak.cpp)
target_link_libraries(hector-soak PRIVATE hector_test_support hector_job_client hector_mission_job
                      hector_result_json)
hector_target_warnings(hector-soak)
add_dependencies(hector-soak hector-trim hector-engine hector-emissions hector-orchestrator)

# Multi-host (issue 16): three network namespaces on a bridge, multicast blocked, a launch document
# over them, the PATM from host 2, the engine killed and restarted, everything stopped and clean.
# Root only (CI runs as root); the fixture removes namespaces a killed run left.
add_test(NAME fixture.netns_cleanup COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/clean_netns.sh)
set_tests_properties(fixture.netns_cleanup PROPERTIES FIXTURES_CLEANUP netns LABELS "integration")
add_test(NAME integration.MultiHost.ThreeHostsLaunchPatmRestartAndCleanStop
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/multihost_test.sh
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} 22)
set_tests_properties(integration.MultiHost.ThreeHostsLaunchPatmRestartAndCleanStop PROPERTIES
  LABELS integration TIMEOUT 300 RUN_SERIAL TRUE FIXTURES_REQUIRED "dds;netns")

add_test(NAME integration.Launch.LocalStartFailureRestartLimitAndStop
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/launch_local_test.sh
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} 27)
set_tests_properties(integration.Launch.LocalStartFailureRestartLimitAndStop PROPERTIES
  LABELS integration TIMEOUT 180 RESOURCE_GROUPS dds_processes:1 FIXTURES_REQUIRED dds)
add_test(NAME integration.MultiHost.PeersProfileDiscoversMoreThanFourParticipantsWithoutMulticast
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/integration/peers_discovery_test.sh
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} 23)
set_tests_properties(integration.MultiHost.PeersProfileDiscoversMoreThanFourParticipantsWithoutMulticast
  PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL TRUE FIXTURES_REQUIRED "dds;netns")

# `make package`: the .deb's contents, dependencies and units (tests/unit/package_test.sh).
add_test(NAME unit.Package.DebHasTheExecutablesProfilesDataModuleAndUnits
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/unit/package_test.sh ${PROJECT_BINARY_DIR} ${HECTOR_BUILD_PYTHON})
set_tests_properties(unit.Package.DebHasTheExecutablesProfilesDataModuleAndUnits PROPERTIES
  LABELS unit TIMEOUT 120)

# The CMake half of the dependency rule: a core target linking the middleware fails configure.
add_test(NAME unit.DependencyRule.CMakeRejectsCoreLinkingMiddleware
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/data/core_link_fixture
                 -B ${CMAKE_CURRENT_BINARY_DIR}/core_link_fixture
                 -DHECTOR_CMAKE_DIR=${PROJECT_SOURCE_DIR}/cmake)
set_tests_properties(unit.DependencyRule.CMakeRejectsCoreLinkingMiddleware PROPERTIES
  LABELS unit
  PASS_REGULAR_EXPRESSION "dependency rule: core target 'bad_core' links fastrtps")

# The expected-deviation record of the validation cases (tests/validation/expected_deviations.csv;
# tests/validation/support/expected_deviation.hpp): no validation case skips on a miss.
add_library(hector_validation_support STATIC validation/support/expected_deviation.cpp)
target_include_directories(hector_validation_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/validation/support)
target_link_libraries(hector_validation_support PUBLIC GTest::gtest PRIVATE hector_test_source_dir)
target_compile_definitions(hector_validation_support PRIVATE
  "HECTOR_EXPECTED_DEVIATIONS_FILE=(std::string(HECTOR_SOURCE_DIR) + \"/tests/validation/expected_deviations.csv\")")
hector_target_warnings(hector_validation_support)
hector_gtest(expected_deviation_test unit SOURCES validation/support/expected_deviation_test.cpp
             LIBS hector_validation_support)

hector_scale_test_timeouts()

# Each shipped profile is parsed by Fast DDS itself in its own process (profiles_test above).
add_subdirectory(mission)
add_subdirectory(topic)
add_subdirectory(emissions)
add_subdirectory(trim)
add_subdirectory(engine)
add_subdirectory(orchestrator)
add_subdirectory(run)
# Fuzz targets (issue 17 item 4): replayed on their corpus and reproducers here (unit.FuzzReplay.*),
# fuzzed by `make fuzz` in the fuzz preset.
add_subdirectory(fuzz)
if(HECTOR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
