# The orchestrator's durable job store (issue 15): SQLite (Debian libsqlite3-dev), WAL mode. No DDS,
# no protobuf: bundles and results are bytes.
find_package(SQLite3 REQUIRED)
add_library(hector_job_store STATIC src/job_store.cpp)
target_include_directories(hector_job_store PUBLIC include)
target_link_libraries(hector_job_store PUBLIC hector_common PRIVATE SQLite::SQLite3)
hector_target_warnings(hector_job_store)
