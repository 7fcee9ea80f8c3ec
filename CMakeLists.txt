# flumen: a weakly compressible SPH engine for free-surface hydraulics.
cmake_minimum_required(VERSION 3.25)
project(flumen VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLUMEN_BUILD_TESTS "Build the test suite" ON)
# libFuzzer targets (clang only; tools/fuzz.sh configures and runs them).
option(FLUMEN_BUILD_FUZZERS "Build the fuzz targets (needs clang)" OFF)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)

# Build tree mirrors the install tree: bin/, lib/, lib/flumen/plugins/.
set(FLUMEN_PLUGIN_DIR "${CMAKE_INSTALL_LIBDIR}/flumen/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(FLUMEN_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/${FLUMEN_PLUGIN_DIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

set(FLUMEN_WARNINGS -Wall -Wextra)

add_subdirectory(core)
add_subdirectory(apps)
include(cmake/FlumenPlugin.cmake)
add_subdirectory(plugins)

if(FLUMEN_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(FLUMEN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Installed CMake package: find_package(flumen 0.1) gives flumen::sdk, flumen::flumen
# and the flumen_add_plugin() function for out-of-tree plugins. While the version is 0.x
# a minor version may change the plugin interface: any 0.1.z satisfies 0.1.
include(CMakePackageConfigHelpers)
install(EXPORT flumenTargets NAMESPACE flumen:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flumen)
configure_package_config_file(cmake/flumenConfig.cmake.in
  "${PROJECT_BINARY_DIR}/flumenConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flumen)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/flumenConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/flumenConfig.cmake" "${PROJECT_BINARY_DIR}/flumenConfigVersion.cmake"
  cmake/FlumenPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flumen)
