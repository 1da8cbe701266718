# hector-orchestrator: the command server and the mission loop over DDS ports.
add_library(hector_orchestrator_node STATIC run_registry.cpp)
target_include_directories(hector_orchestrator_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hector_orchestrator_node PUBLIC hector_dds)
hector_target_warnings(hector_orchestrator_node)

add_executable(hector-orchestrator main.cpp)
target_link_libraries(hector-orchestrator PRIVATE hector_orchestrator_node hector_mission_job)
hector_target_warnings(hector-orchestrator)
install(TARGETS hector-orchestrator RUNTIME DESTINATION bin)
