# Mission definition, flight path and reference missions (issue 4). Label unit: no DDS.
hector_gtest(isa_test unit SOURCES isa_test.cpp LIBS hector_common)
hector_gtest(geodesy_test unit SOURCES geodesy_test.cpp LIBS hector_mission_core)
hector_gtest(flight_path_test unit SOURCES flight_path_test.cpp
             LIBS hector_mission_core hector_mission_config)
hector_gtest(bad_missions_test unit SOURCES bad_missions_test.cpp LIBS hector_config)
hector_gtest(cli_mission_test unit SOURCES cli_mission_test.cpp LIBS nlohmann_json::nlohmann_json)
