# Fixture for the CMake half of the dependency rule: a core target that links the middleware must
# stop the configure step with a message naming the target and the library.
cmake_minimum_required(VERSION 3.25)
project(core_link_fixture LANGUAGES NONE)
include(${HECTOR_CMAKE_DIR}/HectorCoreRule.cmake)
add_library(fastrtps INTERFACE)
add_library(middle INTERFACE)
target_link_libraries(middle INTERFACE fastrtps)
add_library(bad_core INTERFACE)
target_link_libraries(bad_core INTERFACE middle)
hector_mark_core(bad_core)
add_library(good_core INTERFACE)
hector_mark_core(good_core)
hector_check_core_links()
