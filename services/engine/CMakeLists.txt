# hector-engine: the engine service. core/ is the physics (hector_common + nlohmann-json only),
# config/ the engine document -> EngineModel conversion (the only engine code that sees
# protobuf), node/ the DDS adapter (engine_wire: wire types <-> core, shared with
# `hector engine --in-process`).
add_subdirectory(core)
add_subdirectory(config)

add_library(hector_engine_node STATIC node/engine_wire.cpp)
target_include_directories(hector_engine_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(hector_engine_node PUBLIC hector_engine_core hector_dds)
hector_target_warnings(hector_engine_node)

add_executable(hector-engine node/main.cpp)
target_link_libraries(hector-engine PRIVATE hector_engine_node hector_engine_config hector_dds)
hector_target_warnings(hector-engine)
install(TARGETS hector-engine RUNTIME DESTINATION bin)
