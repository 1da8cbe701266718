# Engine core (issue 6): gas properties, flow stations, component maps.
add_subdirectory(core)

# hector-engine: the engine service. core/ and config/ arrive with the engine physics issue.
add_executable(hector-engine node/main.cpp)
target_link_libraries(hector-engine PRIVATE hector_dds)
hector_target_warnings(hector-engine)
install(TARGETS hector-engine RUNTIME DESTINATION bin)
