# Fuzz targets (issue 17 item 4). Each source defines LLVMFuzzerTestOneInput.
# - HECTOR_FUZZ (the `fuzz` preset, clang-16): one libFuzzer executable per target,
#   build-fuzz/bin/fuzz_<target>, all under the custom target hector_fuzz_targets; `make fuzz`
#   (tests/fuzz/run_fuzz.sh) runs them.
# - otherwise (dev build, make test): each source with replay_main.cpp, registered as the unit test
#   unit.FuzzReplay.<target>, which runs every file of corpus/<target>/ and crashes/<target>/.
set(hector_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})

# hector_fuzz_target(NAME SOURCE LIBS...)
function(hector_fuzz_target name source)
  set(libs ${ARGN})
  if(HECTOR_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(hector_fuzz_targets fuzz_${name})
  else()
    add_executable(fuzz_${name} ${source} ${hector_fuzz_dir}/replay_main.cpp)
    add_test(NAME unit.FuzzReplay.${name}
             COMMAND fuzz_${name} ${hector_fuzz_dir}/corpus/${name} ${hector_fuzz_dir}/crashes/${name})
    set_tests_properties(unit.FuzzReplay.${name} PROPERTIES LABELS unit TIMEOUT 60)
  endif()
  target_include_directories(fuzz_${name} PRIVATE ${hector_fuzz_dir})
  if(TARGET hector_test_source_dir)  # make test's build: the path from one TU (tests/CMakeLists.txt)
    target_link_libraries(fuzz_${name} PRIVATE hector_test_source_dir)
  else()
    target_compile_definitions(fuzz_${name} PRIVATE HECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  target_link_libraries(fuzz_${name} PRIVATE ${libs})
  hector_target_warnings(fuzz_${name})
endfunction()

if(HECTOR_FUZZ)
  add_custom_target(hector_fuzz_targets)
endif()

hector_fuzz_target(chunks chunks_fuzz.cpp hector_common)
hector_fuzz_target(documents documents_fuzz.cpp hector_config hector_mission_config
                   hector_trim_config hector_engine_config hector_emissions_config)
hector_fuzz_target(requests requests_fuzz.cpp hector_trim_node hector_trim_config
                   hector_engine_node hector_engine_config hector_emissions_node
                   hector_emissions_config)
hector_fuzz_target(result_codec result_codec_fuzz.cpp hector_mission_job hector_mission_report)
# Defined by tests/CMakeLists.txt; the fuzz preset builds this directory alone (no tests there).
if(COMMAND hector_scale_test_timeouts)
  hector_scale_test_timeouts()
endif()
