# libflumen_core: particles, neighbour search, scheduler, plugin loader, scene, output.
configure_file(include/flumen/version.hpp.in "${PROJECT_BINARY_DIR}/include/flumen/version.hpp" @ONLY)

add_library(flumen_core SHARED
  src/cell_linked_list.cpp
  src/component_blocks.cpp
  src/geometry.cpp
  src/wall_surfaces.cpp
  src/stl_mesh.cpp
  src/log.cpp
  src/parameters.cpp
  src/particle_store.cpp
  src/particle_state.cpp
  src/plugin_catalog.cpp
  src/plugin_errors.cpp
  src/registry.cpp
  src/run_report.cpp
  src/scene.cpp
  src/scene_constants.cpp
  src/simulation.cpp
  src/stage_planner.cpp
  src/time_loop.cpp
  src/vtk_writer.cpp)
add_library(flumen::core ALIAS flumen_core)
set_target_properties(flumen_core PROPERTIES EXPORT_NAME core OUTPUT_NAME flumen_core
                                             VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(flumen_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(flumen_core PUBLIC cxx_std_20)
target_compile_definitions(flumen_core PRIVATE BOOST_DLL_USE_STD_FS)
target_compile_options(flumen_core PRIVATE ${FLUMEN_WARNINGS})
target_link_libraries(flumen_core
  PUBLIC Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE spdlog::spdlog Boost::headers ${CMAKE_DL_LIBS})

install(TARGETS flumen_core EXPORT flumenTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flumen DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES "${PROJECT_BINARY_DIR}/include/flumen/version.hpp" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flumen)
