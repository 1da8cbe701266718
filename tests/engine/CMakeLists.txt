# Engine core (issue 6, first building blocks): W&F gas properties and isentropic steps, flow
# stations, pyCycle-format component maps (label unit).
hector_gtest(engine_gas_test unit SOURCES gas_properties_test.cpp LIBS hector_engine_core)
hector_gtest(engine_map_test unit SOURCES component_map_test.cpp
             LIBS hector_engine_core nlohmann_json::nlohmann_json)
