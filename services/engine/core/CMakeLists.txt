# hector_engine_core: Walsh & Fletcher gas properties, flow stations, pyCycle-format component
# maps, the turboshaft elements, the design point and the off-design solve (methodology §3).
# A core target: links only hector_common and nlohmann-json (header-only, neither DDS nor
# protobuf); no DDS, no protobuf.
add_library(hector_engine_core STATIC
  src/gas_properties.cpp
  src/flow_station.cpp
  src/component_map.cpp
  src/elements.cpp
  src/engine_model.cpp
  src/off_design.cpp
  src/calibration.cpp)
target_include_directories(hector_engine_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_engine_core PUBLIC hector_common PRIVATE nlohmann_json::nlohmann_json)
hector_target_warnings(hector_engine_core)
hector_mark_core(hector_engine_core)
