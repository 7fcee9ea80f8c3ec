flumen_add_plugin(flumen_bodies OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES rigid_body.cpp rigid_body_dynamics.cpp)
install(TARGETS flumen_bodies LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_bodies.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
