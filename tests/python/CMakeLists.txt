# The Python module `hector` (issue 15 item 5). The interpreter is the one the module was built
# for (FindPython3), resolved to its real executable (a pyenv shim is a script).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.executable)"
                OUTPUT_VARIABLE hector_python_interpreter OUTPUT_STRIP_TRAILING_WHITESPACE)
# Unit: the module without services (a Client on test domain 71 in a namespace of its own).
add_test(NAME unit.python.Module
         COMMAND ${hector_python_interpreter} ${CMAKE_CURRENT_SOURCE_DIR}/module_test.py)
set_tests_properties(unit.python.Module PROPERTIES LABELS unit TIMEOUT 120
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HECTOR_TEST_DOMAIN=71;HECTOR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
hector_scale_test_timeouts()
# Integration: docs/examples/sweep_table.py against a private service set (domain 70).
hector_gtest(python_example_test integration DOMAIN 70 LOCK TIMEOUT 420
             SOURCES python_example_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(python_example_test PRIVATE HECTOR_PYTHON="${hector_python_interpreter}"
  HECTOR_PYTHON_MODULE_DIR="${PROJECT_BINARY_DIR}/python")
add_dependencies(python_example_test hector_python hector hector-trim hector-engine hector-emissions
                 hector-orchestrator)
