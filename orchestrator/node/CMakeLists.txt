# hector-orchestrator: the command server. The mission loop arrives with the orchestrator issue.
add_executable(hector-orchestrator main.cpp)
target_link_libraries(hector-orchestrator PRIVATE hector_dds)
hector_target_warnings(hector-orchestrator)
install(TARGETS hector-orchestrator RUNTIME DESTINATION bin)
