# Two libraries:
#   libflumen_sdk  — what a plugin needs: the particle store, parameters and schemas, the
#                    registry, the stage and setup interfaces, logging, the neighbour
#                    list. Its headers (include/flumen/) are the installed SDK.
#   libflumen_core — the engine: scenes, geometry, the plugin catalog and loader, the
#                    stage planner, the time loop, output. Its headers (engine/flumen/)
#                    serve the flumen command and the tests and are not installed.
configure_file(include/flumen/version.hpp.in "${PROJECT_BINARY_DIR}/include/flumen/version.hpp" @ONLY)

add_library(flumen_sdk SHARED
  src/cell_linked_list.cpp
  src/component.cpp
  src/kernel_row.cpp
  src/log.cpp
  src/parameters.cpp
  src/particle_store.cpp
  src/registry.cpp)
add_library(flumen::sdk ALIAS flumen_sdk)
set_target_properties(flumen_sdk PROPERTIES EXPORT_NAME sdk OUTPUT_NAME flumen_sdk
                                            VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(flumen_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(flumen_sdk PUBLIC cxx_std_20)
target_compile_options(flumen_sdk PRIVATE ${FLUMEN_WARNINGS})
target_link_libraries(flumen_sdk
  PUBLIC Eigen3::Eigen TBB::tbb
  PRIVATE spdlog::spdlog)

# The commit the build is configured from: a checkpoint names it, and another build
# refuses the checkpoint (docs/reliability.md).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                OUTPUT_VARIABLE FLUMEN_SOURCE_ID OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE source_id_result)
if(NOT source_id_result EQUAL 0 OR FLUMEN_SOURCE_ID STREQUAL "")
  set(FLUMEN_SOURCE_ID "unknown")
endif()
configure_file(src/source_id.cpp.in "${PROJECT_BINARY_DIR}/core/source_id.cpp" @ONLY)

add_library(flumen_core SHARED
  src/checkpoint.cpp
  src/checkpoint_file.cpp
  "${PROJECT_BINARY_DIR}/core/source_id.cpp"
  src/component_blocks.cpp
  src/frame_fields.cpp
  src/geometry.cpp
  src/wall_surfaces.cpp
  src/stl_mesh.cpp
  src/particle_state.cpp
  src/plugin_catalog.cpp
  src/plugin_errors.cpp
  src/rigid_objects.cpp
  src/run_report.cpp
  src/scene.cpp
  src/scene_schemas.cpp
  src/scene_constants.cpp
  src/simulation.cpp
  src/stage_planner.cpp
  src/time_loop.cpp
  src/vtk_writer.cpp)
add_library(flumen::core ALIAS flumen_core)
set_target_properties(flumen_core PROPERTIES OUTPUT_NAME flumen_core
                                             VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(flumen_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/engine>
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(flumen_core PRIVATE BOOST_DLL_USE_STD_FS)
target_compile_options(flumen_core PRIVATE ${FLUMEN_WARNINGS})
target_link_libraries(flumen_core
  PUBLIC flumen_sdk nlohmann_json::nlohmann_json
  PRIVATE spdlog::spdlog Boost::headers ${CMAKE_DL_LIBS})

install(TARGETS flumen_sdk EXPORT flumenTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS flumen_core LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flumen DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES "${PROJECT_BINARY_DIR}/include/flumen/version.hpp" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flumen)
