flumen_add_plugin(flumen_boundaries OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES boundaries_plugin.cpp dynamic_boundary_crespo2007.cpp dummy_boundary_adami2012.cpp repulsive_boundary_monaghan_kajtar2009.cpp
  semi_analytic_wendland2d.cpp semi_analytic_wendland3d.cpp ghost_boundary_libersky1993.cpp
  semi_analytic_boundary_ferrand2013.cpp)
install(TARGETS flumen_boundaries LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_boundaries.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
