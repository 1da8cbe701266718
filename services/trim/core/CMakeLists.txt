# hector_trim_core: Bo 105 rotor/airframe model and the 6-DOF trim (methodology §2).
# A core target: links only hector_common and Eigen (no protobuf, no DDS).
add_library(hector_trim_core STATIC src/rotor.cpp src/trim.cpp src/trim_point.cpp)
target_include_directories(hector_trim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hector_trim_core PUBLIC hector_common Eigen3::Eigen)
hector_target_warnings(hector_trim_core)
# The rotor quadrature calls sqrt/atan2 ~10^4 times per evaluation and never reads errno.
target_compile_options(hector_trim_core PRIVATE -fno-math-errno)
hector_mark_core(hector_trim_core)
