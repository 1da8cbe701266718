# Shipped Fast DDS profiles, copied into the build tree where executables look for them
# (bin/../share/hector/profiles), exactly as the install tree lays them out.
set(HECTOR_PROFILES localhost.xml lan.xml peers.xml discovery-server.xml secure-localhost.xml secure-lan.xml)
foreach(p IN LISTS HECTOR_PROFILES)
  configure_file(profiles/${p} ${HECTOR_SHARE_DIR}/profiles/${p} COPYONLY)
endforeach()
set(HECTOR_PROFILE_FILES ${HECTOR_PROFILES} PARENT_SCOPE)
install(PROGRAMS install-deps.sh DESTINATION share/hector/deploy)

# systemd template units, one per role (issue 16 item 2): hector-trim@.service and siblings.
foreach(role trim engine emissions orchestrator)
  set(ROLE ${role})
  if(role STREQUAL "orchestrator")
    set(EXTRA_ARGS "--state-dir /var/lib/hector/%i")
    set(STATE_LINE "StateDirectory=hector/%i")
    set(STOP_S 30)   # --grace-period 20 s + the stop of its readers and writers
  else()
    set(EXTRA_ARGS "")
    set(STATE_LINE "")
    set(STOP_S 10)
  endif()
  configure_file(systemd/hector-service@.service.in ${PROJECT_BINARY_DIR}/systemd/hector-${role}@.service @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/systemd/hector-${role}@.service DESTINATION lib/systemd/system)
endforeach()
