# hector-trim: the trim service. core/ and config/ arrive with the trim physics issue.
add_executable(hector-trim node/main.cpp)
target_link_libraries(hector-trim PRIVATE hector_dds)
hector_target_warnings(hector-trim)
install(TARGETS hector-trim RUNTIME DESTINATION bin)
