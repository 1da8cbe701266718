# IDL code generation (fastddsgen at build time, no TypeObjects) and the interface hash.

# hector_interface_hash(OUT_VAR FILES...): SHA-256 over "basename sha256\n" of every IDL file,
# sorted by basename, so the hash changes with any IDL edit and not with the checkout path.
function(hector_interface_hash out_var)
  set(lines "")
  set(files ${ARGN})
  list(SORT files)
  foreach(f IN LISTS files)
    get_filename_component(name ${f} NAME)
    file(SHA256 ${f} h)
    string(APPEND lines "${name} ${h}\n")
  endforeach()
  string(SHA256 total "${lines}")
  set(${out_var} ${total} PARENT_SCOPE)
  set(${out_var}_LINES "${lines}" PARENT_SCOPE)
endfunction()

# fastddsgen runs must not overlap: two concurrent runs over IDL files that include the same file
# race on its preprocessor output (seen: "hector_common.idl:1:0: mismatched input '<EOF>'" in a
# -j2 build). A Ninja job pool of size 1 serializes them (~1.5 s each).
set_property(GLOBAL APPEND PROPERTY JOB_POOLS hector_fastddsgen=1)

# hector_add_idl_library(TARGET IDLS...): one static library of the generated types.
function(hector_add_idl_library target)
  set(gen_dir ${PROJECT_BINARY_DIR}/generated/idl)
  set(sources "")
  foreach(idl IN LISTS ARGN)
    get_filename_component(base ${idl} NAME_WE)
    set(outs ${gen_dir}/${base}.cxx ${gen_dir}/${base}.h
             ${gen_dir}/${base}PubSubTypes.cxx ${gen_dir}/${base}PubSubTypes.h)
    add_custom_command(
      OUTPUT ${outs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
      COMMAND ${FASTDDSGEN} -replace -cs -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}/hector ${idl}
      DEPENDS ${idl} ${ARGN}
      COMMENT "fastddsgen ${base}.idl"
      JOB_POOL hector_fastddsgen
      VERBATIM)
    list(APPEND sources ${gen_dir}/${base}.cxx ${gen_dir}/${base}PubSubTypes.cxx)
  endforeach()
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${gen_dir})
  target_link_libraries(${target} PUBLIC fastcdr fastrtps)
  hector_generated_flags(${target})
endfunction()
