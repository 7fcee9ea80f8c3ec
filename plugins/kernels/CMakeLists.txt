flumen_add_plugin(flumen_kernels OUTPUT_DIRECTORY ${FLUMEN_PLUGIN_OUTPUT_DIR}
  SOURCES kernels_plugin.cpp cubic_spline_kernel.cpp gaussian_kernel.cpp wendland_c2_kernel.cpp
  quintic_spline_kernel.cpp wendland_c4_kernel.cpp)
install(TARGETS flumen_kernels LIBRARY DESTINATION ${FLUMEN_PLUGIN_DIR})
install(FILES ${FLUMEN_PLUGIN_OUTPUT_DIR}/flumen_kernels.manifest.json DESTINATION ${FLUMEN_PLUGIN_DIR})
# No trapping math: lets the compiler vectorise a kernel's clamp (t > 0 ? t : 0) in the
# batch evaluation; flumen enables no floating-point traps, and the values are the same.
target_compile_options(flumen_kernels PRIVATE -fno-trapping-math)
