# The Python module `hector` (issue 15 item 5): a thin pybind11 binding of the job client
# (orchestrator/client), the bundle builder (orchestrator/job) and the result documents
# (orchestrator/results). Built into build/python/ (PYTHONPATH=build/python) and installed into
# HECTOR_PYTHON_INSTALL_DIR under the prefix.
set(HECTOR_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `install` puts the Python module, relative to CMAKE_INSTALL_PREFIX")

pybind11_add_module(hector_python MODULE NO_EXTRAS hector_module.cpp)
set_target_properties(hector_python PROPERTIES
  OUTPUT_NAME hector
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(hector_python PRIVATE hector_job_client hector_result_json hector_mission_job hector_dds
  hector_common)
hector_target_warnings(hector_python)
# The module finds share/hector (the default Fast DDS profile) relative to its own file: from
# build/python/ and from <prefix>/HECTOR_PYTHON_INSTALL_DIR.
file(RELATIVE_PATH hector_python_to_prefix "/prefix/${HECTOR_PYTHON_INSTALL_DIR}" "/prefix")
target_compile_definitions(hector_python PRIVATE HECTOR_PYTHON_TO_PREFIX="${hector_python_to_prefix}")
install(TARGETS hector_python LIBRARY DESTINATION ${HECTOR_PYTHON_INSTALL_DIR})
