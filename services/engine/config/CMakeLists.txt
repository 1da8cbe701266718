# hector_engine_config: engine document (+ calibration file + map files) -> EngineModel; the
# resolver that makes the self-contained model text the service receives.
add_library(hector_engine_config STATIC src/engine_loader.cpp)
target_include_directories(hector_engine_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_engine_config PUBLIC hector_config hector_engine_core)
hector_target_warnings(hector_engine_config)
