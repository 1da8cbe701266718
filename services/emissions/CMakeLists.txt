# hector-emissions: the emissions service. core/ holds the thermo and equilibrium models; the NOx
# kinetics, the reactor chain, config/ and the serving node arrive with the rest of issue 7.
add_subdirectory(core)

# Shipped thermo data (NASA CEA subset, Apache-2.0, with its LICENSE and NOTICE), copied where
# executables look for it (bin/../share/hector/data/thermo), as the install tree lays it out.
foreach(f nasa9_cea_subset.inp LICENSE-NASA-CEA.txt NOTICE-NASA-CEA.txt)
  configure_file(${PROJECT_SOURCE_DIR}/data/thermo/${f} ${HECTOR_SHARE_DIR}/data/thermo/${f} COPYONLY)
endforeach()

add_executable(hector-emissions node/main.cpp)
target_link_libraries(hector-emissions PRIVATE hector_dds)
hector_target_warnings(hector-emissions)
install(TARGETS hector-emissions RUNTIME DESTINATION bin)
