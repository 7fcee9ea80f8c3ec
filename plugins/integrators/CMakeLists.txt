flumen_add_plugin(flumen_integrators OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES integrators_plugin.cpp symplectic_integrator.cpp velocity_verlet_integrator.cpp)
install(TARGETS flumen_integrators LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_integrators.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
