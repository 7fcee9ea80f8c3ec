flumen_add_plugin(flumen_fluid OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES fluid_plugin.cpp continuity_equation.cpp momentum_equation.cpp
  weakly_compressible_fluid.cpp)
install(TARGETS flumen_fluid LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_fluid.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
