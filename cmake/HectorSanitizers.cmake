# HECTOR_SANITIZE: a list of sanitizers (address;undefined or thread) for the asan/tsan presets.
set(HECTOR_SANITIZE "" CACHE STRING "Sanitizers to enable (address;undefined | thread)")
if(HECTOR_SANITIZE)
  list(JOIN HECTOR_SANITIZE "," _hector_san)
  add_compile_options(-fsanitize=${_hector_san} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${_hector_san})
endif()
