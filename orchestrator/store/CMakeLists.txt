# The orchestrator's durable job store (issue 15): SQLite (Debian libsqlite3-dev), WAL mode. No DDS,
# no protobuf: bundles and results are bytes.
find_package(SQLite3 REQUIRED)
add_library(hector_job_store STATIC src/job_store.cpp)
target_include_directories(hector_job_store PUBLIC include)
target_link_libraries(hector_job_store PUBLIC hector_common PRIVATE SQLite::SQLite3)
hector_target_warnings(hector_job_store)

# hector record / replay files (issue 16 item 5): rosbag2's sqlite3 layout, payloads as bytes.
add_library(hector_record_file STATIC src/record_file.cpp)
target_include_directories(hector_record_file PUBLIC include)
target_link_libraries(hector_record_file PUBLIC hector_common PRIVATE SQLite::SQLite3)
hector_target_warnings(hector_record_file)
