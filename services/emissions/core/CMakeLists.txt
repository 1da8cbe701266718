# hector_emissions_core: NASA-9 thermo (CEA thermo.inp reader), reactant mixtures, gas-phase
# chemical equilibrium (Gordon & McBride element-potential method), the NOx kinetics (extended
# Zeldovich + N2O route, integrated with SUNDIALS CVODE through an RAII wrapper) and the
# four-zone stirred-reactor chain. A core target: links only hector_common, Eigen and SUNDIALS;
# no DDS, no protobuf.
find_package(SUNDIALS 6 REQUIRED CONFIG)
add_library(hector_emissions_core STATIC
  src/nasa9.cpp
  src/equilibrium.cpp
  src/reactants.cpp
  src/cvode_integrator.cpp
  src/nox_kinetics.cpp
  src/reactor_chain.cpp)
target_include_directories(hector_emissions_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_emissions_core PUBLIC hector_common
  PRIVATE Eigen3::Eigen SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
hector_target_warnings(hector_emissions_core)
hector_mark_core(hector_emissions_core)
