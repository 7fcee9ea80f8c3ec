# The `flumen` command line.
add_executable(flumen flumen_main.cpp study.cpp study_parse.cpp study_metrics.cpp)
add_executable(flumen::flumen ALIAS flumen)
target_compile_options(flumen PRIVATE ${FLUMEN_WARNINGS})
target_link_libraries(flumen PRIVATE flumen::core Boost::program_options spdlog::spdlog TBB::tbb
                                     nlohmann_json::nlohmann_json)
target_compile_definitions(flumen PRIVATE FLUMEN_SOURCE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
install(FILES ${PROJECT_SOURCE_DIR}/tools/plot_study.py DESTINATION ${CMAKE_INSTALL_DATADIR}/flumen)
install(TARGETS flumen EXPORT flumenTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The machine's memory bandwidth and flop rate, for the roofline of docs/performance.md.
add_executable(roofline_bench roofline_bench.cpp)
target_compile_options(roofline_bench PRIVATE ${FLUMEN_WARNINGS})
target_link_libraries(roofline_bench PRIVATE TBB::tbb)
