# Warning flags for project targets. Generated code (fastddsgen, protoc) uses hector_generated_flags.
function(hector_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(HECTOR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

function(hector_generated_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wno-pedantic -Wno-unused-parameter
                                           -Wno-unused-variable -Wno-deprecated-declarations)
endfunction()
