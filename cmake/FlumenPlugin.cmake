# flumen_add_plugin(NAME SOURCES ... [OUTPUT_DIRECTORY DIR]): builds a flumen plugin
# library against the SDK (flumen::sdk) and writes its manifest (NAME.manifest.json, the
# component list and schemas) beside it, using the `flumen manifest` command. Works in
# the flumen tree and against an installed flumen. Without a build type (single-config
# generators) the plugin is built optimised, as Release: a stage compiled without
# optimisation runs tens of times slower.
function(flumen_add_plugin name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE flumen::sdk)
  get_property(multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
  if(NOT multi_config AND NOT CMAKE_BUILD_TYPE)
    target_compile_options(${name} PRIVATE -O3)
    target_compile_definitions(${name} PRIVATE NDEBUG)
  endif()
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
