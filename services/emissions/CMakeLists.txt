# hector-emissions: the emissions service. core/ is the physics (thermo, equilibrium, NOx kinetics,
# reactor chain; hector_common + Eigen + SUNDIALS only), config/ the combustor and calibration
# documents -> CombustorModel (the only emissions code that sees protobuf), node/ the DDS adapter
# (emissions_wire: wire types <-> core, shared with `hector emissions --in-process`).
add_subdirectory(core)
add_subdirectory(config)

# Shipped thermo data (NASA CEA subset, Apache-2.0, with its LICENSE and NOTICE), copied where
# executables look for it (bin/../share/hector/data/thermo), as the install tree lays it out.
foreach(f nasa9_cea_subset.inp LICENSE-NASA-CEA.txt NOTICE-NASA-CEA.txt)
  configure_file(${PROJECT_SOURCE_DIR}/data/thermo/${f} ${HECTOR_SHARE_DIR}/data/thermo/${f} COPYONLY)
endforeach()

add_library(hector_emissions_node STATIC node/emissions_wire.cpp node/equilibrium_wire.cpp)
target_include_directories(hector_emissions_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(hector_emissions_node PUBLIC hector_emissions_core hector_dds)
hector_target_warnings(hector_emissions_node)

add_executable(hector-emissions node/main.cpp)
target_link_libraries(hector-emissions PRIVATE hector_emissions_node hector_emissions_config hector_dds)
hector_target_warnings(hector-emissions)
install(TARGETS hector-emissions RUNTIME DESTINATION bin)
