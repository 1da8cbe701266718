# hector-trim: the trim service. core/ is the physics (Eigen + hector_common only), config/ the
# aircraft document -> AircraftModel conversion (the only trim code that sees protobuf), node/ the
# DDS adapter (trim_wire: wire types <-> core, shared with `hector trim --in-process`).
add_subdirectory(core)
add_subdirectory(config)

add_library(hector_trim_node STATIC node/trim_wire.cpp)
target_include_directories(hector_trim_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(hector_trim_node PUBLIC hector_trim_core hector_dds)
hector_target_warnings(hector_trim_node)

add_executable(hector-trim node/main.cpp)
target_link_libraries(hector-trim PRIVATE hector_trim_node hector_trim_config hector_dds)
hector_target_warnings(hector-trim)
install(TARGETS hector-trim RUNTIME DESTINATION bin)
