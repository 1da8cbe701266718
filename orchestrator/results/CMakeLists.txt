# hector_result_json: the JSON result document of every job kind as text — what `hector run`,
# `hector performance`, `hector payload-range` and `hector results JOB --json` write, and what the
# Python module's Job.result() parses; the status and progress-event
# objects of `hector status --json` and `hector watch --json`. One builder per kind, shared by the CLI and Python.
add_library(hector_result_json STATIC src/result_json.cpp)
target_include_directories(hector_result_json PUBLIC include)
target_link_libraries(hector_result_json PUBLIC hector_mission_job hector_mission_report
  hector_job_client nlohmann_json::nlohmann_json)
hector_target_warnings(hector_result_json)
