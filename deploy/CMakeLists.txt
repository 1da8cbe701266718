# Shipped Fast DDS profiles, copied into the build tree where executables look for them
# (bin/../share/hector/profiles), exactly as the install tree lays them out.
set(HECTOR_PROFILES localhost.xml lan.xml peers.xml discovery-server.xml)
foreach(p IN LISTS HECTOR_PROFILES)
  configure_file(profiles/${p} ${HECTOR_SHARE_DIR}/profiles/${p} COPYONLY)
endforeach()
set(HECTOR_PROFILE_FILES ${HECTOR_PROFILES} PARENT_SCOPE)
install(PROGRAMS install-deps.sh DESTINATION share/hector/deploy)
