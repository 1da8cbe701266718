# hector-emissions: the emissions service. core/ and config/ arrive with the emissions physics issue.
add_executable(hector-emissions node/main.cpp)
target_link_libraries(hector-emissions PRIVATE hector_dds)
hector_target_warnings(hector-emissions)
install(TARGETS hector-emissions RUNTIME DESTINATION bin)
