# hector_config: the code that sees protobuf — reads text-format documents, reports syntax errors
# with file:line:column, and validates their semantics, reporting every violation.
add_library(hector_config STATIC
  src/diagnostic.cpp
  src/document.cpp
  src/checker.cpp
  src/validators.cpp
  src/study_validators.cpp
  src/sweep.cpp
  src/launch.cpp
  src/launch_validators.cpp
  src/mass_model.cpp)
target_include_directories(hector_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_config PUBLIC hector_common hector_proto)
hector_target_warnings(hector_config)
