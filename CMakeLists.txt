cmake_minimum_required(VERSION 3.25)
project(hector VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake /usr/share/cmake/geographiclib)

option(HECTOR_WERROR "Treat warnings as errors on project targets" OFF)
option(HECTOR_BUILD_TESTS "Build the test suite" ON)
option(HECTOR_BUILD_BENCHMARKS "Build the benchmarks" OFF)
option(HECTOR_CCACHE "Compile through ccache when it is installed" ON)
# Fault injection for tests (issue 17 item 3): the services' --test-crash-after flag (SIGKILL
# itself mid-run, for failover tests) exists only in a build with this ON — the dev/ci/asan/tsan
# presets, which run the tests. The default, the release preset and `make package` leave it out,
# so production binaries carry no self-kill flag.
option(HECTOR_TEST_HOOKS "Compile the services' test-only fault-injection flags" OFF)
if(HECTOR_TEST_HOOKS)
  add_compile_definitions(HECTOR_TEST_HOOKS=1)
endif()
# libFuzzer targets of tests/fuzz (issue 17 item 4): the `fuzz` preset (clang-16, HECTOR_SANITIZE
# fuzzer-no-link;address;undefined). Without it the same sources are replay tests of make test.
option(HECTOR_FUZZ "Build the libFuzzer targets (tests/fuzz; needs clang)" OFF)

# ccache (Debian package, installed by deploy/install-deps.sh): a rebuild of unchanged sources, in
# this tree or another clone or worktree under the same parent (base_dir), is a cache hit.
find_program(HECTOR_CCACHE_PROGRAM ccache)
if(HECTOR_CCACHE AND HECTOR_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  get_filename_component(hector_ccache_base ${PROJECT_SOURCE_DIR}/.. ABSOLUTE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${hector_ccache_base}
      CCACHE_NOHASHDIR=true ${HECTOR_CCACHE_PROGRAM})
  message(STATUS "ccache: ${HECTOR_CCACHE_PROGRAM} (base_dir ${hector_ccache_base})")
endif()

include(HectorWarnings)
include(HectorSanitizers)

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf 3.21 REQUIRED)
find_package(spdlog 1.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(GeographicLib REQUIRED)
if(NOT TARGET hector::geographiclib)
  add_library(hector_geographiclib INTERFACE)
  target_include_directories(hector_geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(hector_geographiclib INTERFACE ${GeographicLib_LIBRARIES})
  add_library(hector::geographiclib ALIAS hector_geographiclib)
endif()

# The Python module `hector` (python/, issue 15 item 5): pybind11 (Debian pybind11-dev) on the
# Python 3 headers (python3-dev). ON by default when both are found, OFF in sanitizer builds (an
# instrumented module cannot load into an uninstrumented python3). A shared module links the
# static libraries, so every target is compiled position-independent when it is built.
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(pybind11_FOUND AND NOT HECTOR_SANITIZE)
  set(hector_python_default ON)
else()
  set(hector_python_default OFF)
endif()
option(HECTOR_BUILD_PYTHON "Build the Python module hector (needs pybind11-dev, python3-dev)" ${hector_python_default})
if(HECTOR_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "HECTOR_BUILD_PYTHON is ON but pybind11 was not found: install pybind11-dev "
                        "and python3-dev (deploy/install-deps.sh), or configure with -DHECTOR_BUILD_PYTHON=OFF")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  message(STATUS "Python module: pybind11 ${pybind11_VERSION}, Python ${Python3_VERSION} (build/python)")
else()
  message(STATUS "Python module: off (pybind11-dev or python3-dev missing, a sanitizer build, or HECTOR_BUILD_PYTHON=OFF)")
endif()

find_program(FASTDDSGEN fastddsgen REQUIRED)
find_program(FASTDDS_TOOL fastdds)

# Shipped runtime files live in the build tree exactly where an install puts them, so executables
# find them relative to themselves (bin/../share/hector).
set(HECTOR_SHARE_DIR ${PROJECT_BINARY_DIR}/share/hector)

include(HectorIdl)
include(HectorCoreRule)

add_subdirectory(idl)
add_subdirectory(services/common)
add_subdirectory(services/config)
add_subdirectory(services/dds)
add_subdirectory(services/trim)
add_subdirectory(services/engine)
add_subdirectory(services/emissions)
add_subdirectory(orchestrator)
add_subdirectory(deploy)
if(HECTOR_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(HECTOR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(HECTOR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Unity builds (issue 18 item 5): libraries whose sources share heavy headers (the generated DDS
# types, the document schemas, GeographicLib) compile in batches, each batch parsing them once.
# Not protoc's output (every .pb.cc defines the same file-static tables) nor the engine and
# emissions cores (each source keeps its own number formatting for its messages). The hector CLI,
# hector_dds and hector_mission_job set theirs beside their sources.
foreach(_unity_target hector_idl hector_config hector_mission_core hector_common)
  set_target_properties(${_unity_target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endforeach()

hector_check_core_links()

# `make package`: a .deb of the executables, profiles, data, the Python module and the systemd
# units (issue 16 item 2); its library dependencies from dpkg-shlibdeps.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hector)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "mission-level rotorcraft, engine and emissions assessment")
set(CPACK_PACKAGE_CONTACT "hector developers <hector@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fastdds-tools, gnuplot-nox, python3")
set(CPACK_STRIP_FILES ON)
include(CPack)

install(DIRECTORY ${HECTOR_SHARE_DIR}/ DESTINATION share/hector)
# Shipped models and missions (aircraft, missions, thermo data, maps) with their provenance files.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION share/hector/data)
