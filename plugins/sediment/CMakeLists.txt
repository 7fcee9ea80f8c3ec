flumen_add_plugin(flumen_sediment OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES mohr_coulomb_sediment.cpp sediment_model.cpp)
install(TARGETS flumen_sediment LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_sediment.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
