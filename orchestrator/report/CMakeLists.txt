# hector_mission_report: the one writer of mission results — JSON result document, CSV time
# history, gnuplot plots, text summary. Plain C++ on the core result struct: no DDS, no protobuf.
add_library(hector_mission_report STATIC src/report.cpp)
target_include_directories(hector_mission_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_mission_report PUBLIC hector_mission_core nlohmann_json::nlohmann_json)
hector_target_warnings(hector_mission_report)
hector_mark_core(hector_mission_report)
