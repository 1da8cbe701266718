# hector_mission_config: mission document (protobuf text format) -> plain mission structs.
# The only orchestrator code that sees protobuf (architecture §2, the dependency rule).
add_library(hector_mission_config STATIC src/mission_loader.cpp src/mission_writer.cpp src/study_loader.cpp)
target_include_directories(hector_mission_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_mission_config PUBLIC hector_config hector_mission_core)
hector_target_warnings(hector_mission_config)
