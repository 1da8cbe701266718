# hector-orchestrator: the durable job server (v2 job protocol over the SQLite job store) and the
# mission loop and studies over DDS ports.
add_library(hector_orchestrator_node STATIC job_server.cpp)
target_include_directories(hector_orchestrator_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hector_orchestrator_node PUBLIC hector_idl hector_job_store hector_common spdlog::spdlog)
hector_target_warnings(hector_orchestrator_node)

add_executable(hector-orchestrator main.cpp)
target_link_libraries(hector-orchestrator PRIVATE hector_orchestrator_node hector_mission_job hector_dds)
hector_target_warnings(hector-orchestrator)
install(TARGETS hector-orchestrator RUNTIME DESTINATION bin)
