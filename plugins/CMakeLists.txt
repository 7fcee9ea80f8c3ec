# One shared library per plugin family, each with its manifest, under lib/flumen/plugins.
foreach(family kernels eos fluid viscosity boundaries integrators probes)
  add_subdirectory(${family})
endforeach()
