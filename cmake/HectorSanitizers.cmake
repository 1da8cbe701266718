# HECTOR_SANITIZE: a list of sanitizers (address;undefined or thread) for the asan/tsan presets.
set(HECTOR_SANITIZE "" CACHE STRING "Sanitizers to enable (address;undefined | thread)")
if(HECTOR_SANITIZE)
  list(JOIN HECTOR_SANITIZE "," _hector_san)
  add_compile_options(-fsanitize=${_hector_san} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${_hector_san})
  if("thread" IN_LIST HECTOR_SANITIZE)
    # Protobuf 3.21's MapFieldBase (google/protobuf/map_field.h) has two more members when
    # __SANITIZE_THREAD__ is defined, and Debian's libprotobuf.so is built without it: code compiled
    # with -fsanitize=thread and the library disagree on the layout of every map field, which
    # crashed the first TSan run in TextFormat's parse of a launch document's `environment` map
    # (SEGV reading MapFieldBase::repeated_field_, 2026-12-22) and corrupts the result documents'
    # maps silently. So the macro is undefined: the instrumentation does not depend on it, and
    # libstdc++'s one use of it (_GLIBCXX_TSAN: shared_ptr's release without the unique-owner shortcut
    # TSan cannot follow) is kept by defining that directly.
    add_compile_options(-U__SANITIZE_THREAD__ -D_GLIBCXX_TSAN=1)
  endif()
endif()
