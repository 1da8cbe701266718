add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(node)
add_subdirectory(cli)
