# hector_emissions_core: NASA-9 thermo (CEA thermo.inp reader), reactant mixtures and gas-phase
# chemical equilibrium (Gordon & McBride element-potential method). A core target: links only
# hector_common and Eigen (SUNDIALS arrives with the NOx kinetics); no DDS, no protobuf.
add_library(hector_emissions_core STATIC
  src/nasa9.cpp
  src/equilibrium.cpp
  src/reactants.cpp)
target_include_directories(hector_emissions_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_emissions_core PUBLIC hector_common PRIVATE Eigen3::Eigen)
hector_target_warnings(hector_emissions_core)
hector_mark_core(hector_emissions_core)
