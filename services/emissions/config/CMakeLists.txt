# hector_emissions_config: combustor and calibration documents (protobuf text format) ->
# hector::emissions::CombustorModel, and the resolved self-contained model text (identity =
# SHA-256) that travels to the emissions service. The only emissions code that sees protobuf.
add_library(hector_emissions_config STATIC src/combustor_loader.cpp)
target_include_directories(hector_emissions_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_emissions_config PUBLIC hector_config hector_emissions_core)
hector_target_warnings(hector_emissions_config)
