flumen_add_plugin(flumen_motions OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES prescribed_motion.cpp time_series.cpp)
install(TARGETS flumen_motions LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_motions.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
