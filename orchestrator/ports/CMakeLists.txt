# hector_orchestrator_ports: the orchestrator core's ports over the v1 wire types — in-process
# (the services' own batch solvers called here) and DDS (request clients). One conversion
# (port_wire) for both, so in-process and service runs agree bit for bit.
add_library(hector_orchestrator_ports STATIC port_wire.cpp mission_ports.cpp)
target_include_directories(hector_orchestrator_ports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hector_orchestrator_ports PUBLIC hector_mission_core hector_dds)
hector_target_warnings(hector_orchestrator_ports)
