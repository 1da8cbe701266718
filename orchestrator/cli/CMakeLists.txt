# hector: the command line (CLI11).
add_executable(hector main.cpp validate_command.cpp node_command.cpp topic_command.cpp mission_command.cpp
  equilibrium_command.cpp emissions_command.cpp trim_command.cpp foca_command.cpp)
target_link_libraries(hector PRIVATE hector_config hector_mission_config hector_mission_core
  hector_emissions_core hector_emissions_node hector_emissions_config hector_trim_node hector_trim_config hector_dds)
# `hector engine` / `hector engine calibrate` (issue 6).
target_sources(hector PRIVATE engine_command.cpp)
target_link_libraries(hector PRIVATE hector_engine_node hector_engine_config)
target_sources(hector PRIVATE run_command.cpp orchestrator_session.cpp study_session.cpp service_launcher.cpp trim_calibrate_command.cpp performance_command.cpp
  payload_range_command.cpp jobs_command.cpp sweep_command.cpp launch_command.cpp security_command.cpp)
target_link_libraries(hector PRIVATE hector_mission_job hector_mission_report hector_job_client
  hector_result_json)
# `hector record` / `replay` (issue 16 item 5) and the helpers of the monitoring verbs.
target_sources(hector PRIVATE record_command.cpp monitor_support.cpp)
target_link_libraries(hector PRIVATE hector_record_file)
# `hector security init` (issue 16 item 4): certificates and S/MIME documents with OpenSSL 3.
target_link_libraries(hector PRIVATE OpenSSL::Crypto)
hector_target_warnings(hector)
install(TARGETS hector RUNTIME DESTINATION bin)
# Unity build (issue 18 item 5): every command file includes CLI11 2.1, whose header alone costs
# ~5 s of compile time per translation unit (it defines its validators in every one); batching
# the command files pays that, and the shared Fast DDS / protobuf headers, once per batch.
set_target_properties(hector PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
