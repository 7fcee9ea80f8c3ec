# Builds the SDK snippets of tests/sdk: the declared access compiles; writing through a
# read handle, reaching the particle store undeclared and writing the kind column do not,
# each with the compiler's reason (so a failure for another cause does not pass).
function(build target)
  execute_process(COMMAND ${CMAKE_COMMAND} --build "${BUILD_DIR}" --target ${target}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(rc ${rc} PARENT_SCOPE)
  set(out "${out}${err}" PARENT_SCOPE)
endfunction()
build(sdk_declared_access)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the declared access does not compile:\n${out}")
endif()
foreach(case_reason "write_through_reading;read-only" "undeclared_store_access;private"
                    "write_to_kind;may only read them")
  list(GET case_reason 0 case)
  list(GET case_reason 1 reason)
  build(sdk_${case})
  if(rc EQUAL 0)
    message(FATAL_ERROR "tests/sdk/${case}.cpp compiled; the SDK must refuse it")
  endif()
  if(NOT out MATCHES "${reason}")
    message(FATAL_ERROR "tests/sdk/${case}.cpp failed, but not for '${reason}':\n${out}")
  endif()
  message(STATUS "${case}: refused (${reason})")
endforeach()
