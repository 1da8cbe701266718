# hector_mission_core: mission model (plain SI structs), WGS 84 flight path, the segmenter and the
# mission loop against the trim/engine/emissions ports (mission_runner, ports.hpp).
# A core target: links only hector_common and GeographicLib (no protobuf, no DDS).
add_library(hector_mission_core STATIC
  src/geodesy.cpp
  src/mission.cpp
  src/flight_path.cpp
  src/segmenter.cpp
  src/mission_runner.cpp
  src/level_flight.cpp
  src/performance.cpp
  src/ports.cpp
  src/payload_range.cpp)
target_include_directories(hector_mission_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_mission_core PUBLIC hector_common hector::geographiclib)
hector_target_warnings(hector_mission_core)
hector_mark_core(hector_mission_core)
