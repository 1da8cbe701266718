# hector_trim_config: aircraft document (protobuf text format) -> hector::trim::AircraftModel.
add_library(hector_trim_config STATIC src/aircraft_loader.cpp)
target_include_directories(hector_trim_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_trim_config PUBLIC hector_config hector_trim_core)
hector_target_warnings(hector_trim_config)
