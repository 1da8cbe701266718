# hector_mission_job: bundle a mission with every document it references, load a bundle into
# models, in-process ports, and the result codec (protobuf). Shared by `hector run` and
# hector-orchestrator.
add_library(hector_mission_job STATIC bundle_documents.cpp mission_job.cpp result_codec.cpp study_job.cpp
  study_codec.cpp sweep_study.cpp sweep_writer.cpp)
target_include_directories(hector_mission_job PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hector_mission_job PUBLIC hector_orchestrator_ports hector_mission_config
  hector_trim_config hector_trim_node hector_engine_config hector_engine_node
  hector_emissions_config hector_emissions_node hector_proto
  nlohmann_json::nlohmann_json)
hector_target_warnings(hector_mission_job)
# Unity build (issue 18 item 5): the seven sources share the protobuf result/study schemas and the
# model headers (~115k preprocessed lines each); two batches parse them twice instead of seven times.
set_target_properties(hector_mission_job PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
