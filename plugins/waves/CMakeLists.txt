flumen_add_plugin(flumen_waves OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES waves_plugin.cpp linear_wave_theory.cpp piston_wavemaker.cpp flap_wavemaker.cpp
  damping_zone.cpp wave_gauge.cpp)
install(TARGETS flumen_waves LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_waves.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
