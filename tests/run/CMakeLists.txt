# The mission job through the orchestrator: command handler (unit), `hector run` through spawned
# services against --in-process (integration), PATM and LEM (validation).
hector_gtest(job_server_test unit SOURCES job_server_test.cpp LIBS hector_orchestrator_node)
hector_gtest(job_service_test integration DOMAIN 18 LOCK TIMEOUT 900
             SOURCES job_service_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(job_service_test hector hector-trim hector-engine hector-emissions hector-orchestrator)
hector_gtest(run_service_test integration DOMAIN 14 LOCK TIMEOUT 600
             SOURCES run_service_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(run_service_test hector hector-trim hector-engine hector-emissions
                 hector-orchestrator)
hector_gtest(result_codec_test unit TIMEOUT 120 SOURCES result_codec_test.cpp
             LIBS hector_mission_job hector_mission_report)
hector_gtest(mission_validation_test validation TIMEOUT 900 SOURCES mission_validation_test.cpp
             LIBS hector_mission_job hector_mission_report nlohmann_json::nlohmann_json)
add_dependencies(mission_validation_test hector)
# Study jobs (issue 14 item 4): the study result codec and RunStudy on the in-process trim (unit),
# study documents and their located errors (unit), `hector performance` through private services
# against --in-process with a killed replica (integration).
hector_gtest(study_codec_test unit TIMEOUT 120 SOURCES study_codec_test.cpp LIBS hector_mission_job)
hector_gtest(study_document_test unit SOURCES study_document_test.cpp LIBS hector_mission_config)
add_dependencies(study_document_test hector)
# The payload-range study kind (issue 14 item 4): codec, document, concurrency (unit); through
# private services with two replicas and with a replica killed (integration).
hector_gtest(payload_range_study_test unit TIMEOUT 240 SOURCES payload_range_study_test.cpp
             LIBS hector_mission_job)
add_dependencies(payload_range_study_test hector)
hector_gtest(payload_range_service_test integration DOMAIN 16 LOCK TIMEOUT 300
             SOURCES payload_range_service_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(payload_range_service_test hector hector-trim hector-engine hector-orchestrator)
hector_gtest(study_service_test integration DOMAIN 15 LOCK TIMEOUT 240
             SOURCES study_service_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(study_service_test hector hector-trim hector-engine hector-orchestrator)
# The sweep study kind (issue 15 item 1): document and validator errors, codec, in-process runs
# against the same missions run alone, the checkpoint hook, cancel (unit).
hector_gtest(sweep_study_test unit TIMEOUT 240 SOURCES sweep_study_test.cpp
             LIBS hector_mission_job nlohmann_json::nlohmann_json)
add_dependencies(sweep_study_test hector)
hector_gtest(sweep_service_test integration DOMAIN 17 LOCK TIMEOUT 600
             SOURCES sweep_service_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(sweep_service_test hector hector-trim hector-engine hector-emissions
                 hector-orchestrator)
