flumen_add_plugin(flumen_diffusion OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES density_diffusion.cpp)
install(TARGETS flumen_diffusion LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_diffusion.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
