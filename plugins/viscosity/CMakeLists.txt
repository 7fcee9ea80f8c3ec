flumen_add_plugin(flumen_viscosity OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES artificial_viscosity_monaghan1992.cpp)
install(TARGETS flumen_viscosity LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_viscosity.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
