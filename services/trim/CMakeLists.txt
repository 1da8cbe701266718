# hector-trim: the trim service. core/ is the physics (Eigen + hector_common only), config/ the
# aircraft document -> AircraftModel conversion (the only trim code that sees protobuf).
add_subdirectory(core)
add_subdirectory(config)

add_executable(hector-trim node/main.cpp)
target_link_libraries(hector-trim PRIVATE hector_dds)
hector_target_warnings(hector-trim)
install(TARGETS hector-trim RUNTIME DESTINATION bin)
