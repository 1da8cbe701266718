# hector_common: units, errors, solver Summary, logging setup, build identity, runtime paths.
# No DDS, no protobuf (the dependency rule).
configure_file(build_info.cpp.in ${PROJECT_BINARY_DIR}/generated/common/build_info.cpp @ONLY)
add_library(hector_common STATIC
  src/errors.cpp
  src/status.cpp
  src/logging.cpp
  src/paths.cpp
  src/identity.cpp
  src/isa.cpp
  src/sha256.cpp
  src/foca.cpp
  src/vne.cpp
  src/clock.cpp
  src/spawn.cpp
  src/input_check.cpp
  src/chunks.cpp
  src/compute_pool.cpp
  ${PROJECT_BINARY_DIR}/generated/common/build_info.cpp)
target_include_directories(hector_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_common PUBLIC spdlog::spdlog Threads::Threads PRIVATE OpenSSL::Crypto)
hector_target_warnings(hector_common)
hector_mark_core(hector_common)
