# flumen_add_plugin(NAME SOURCES ...): builds a flumen plugin library and writes its
# manifest (NAME.manifest.json, the component list and schemas) beside it, using the
# `flumen manifest` command. Works in the flumen tree and against an installed flumen.
function(flumen_add_plugin name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE flumen::core)
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                           PREFIX "lib")
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${ARG_OUTPUT_DIRECTORY}")
  endif()
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND flumen::flumen manifest $<TARGET_FILE:${name}> -o $<TARGET_FILE_DIR:${name}>/${name}.manifest.json
    COMMENT "Writing manifest of ${name}")
endfunction()
