# The job client of hector-orchestrator's v2 protocol (issue 15): the `hector` job verbs and the
# Python module use it. DDS, no protobuf.
add_library(hector_job_client STATIC src/job_client.cpp)
target_include_directories(hector_job_client PUBLIC include)
target_link_libraries(hector_job_client PUBLIC hector_dds hector_idl)
hector_target_warnings(hector_job_client)
