flumen_add_plugin(flumen_eos OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES tait_equation_of_state.cpp)
install(TARGETS flumen_eos LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_eos.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
