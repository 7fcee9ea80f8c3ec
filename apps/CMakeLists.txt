# The `flumen` command line.
add_executable(flumen flumen_main.cpp)
add_executable(flumen::flumen ALIAS flumen)
target_compile_options(flumen PRIVATE ${FLUMEN_WARNINGS})
target_link_libraries(flumen PRIVATE flumen::core Boost::program_options spdlog::spdlog TBB::tbb)
install(TARGETS flumen EXPORT flumenTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
