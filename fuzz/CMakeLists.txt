# libFuzzer targets: the scene loader and validator, and the STL reader. Configure the
# whole build with clang and -fsanitize=fuzzer-no-link,address,undefined (tools/fuzz.sh).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FLUMEN_BUILD_FUZZERS needs clang (CXX=clang++); see tools/fuzz.sh")
endif()
foreach(target scene_fuzzer stl_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE flumen::core)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
  target_compile_options(${target} PRIVATE ${FLUMEN_WARNINGS} -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(${target} flumen_kernels flumen_eos flumen_fluid flumen_viscosity
                   flumen_boundaries flumen_integrators flumen_probes flumen_diffusion
                   flumen_motions flumen_initial flumen_corrections flumen_waves)
endforeach()
