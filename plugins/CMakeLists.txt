# One shared library per plugin family, each with its manifest, under lib/flumen/plugins.
foreach(family kernels eos fluid viscosity diffusion boundaries integrators probes motions initial corrections waves bodies sediment)
  add_subdirectory(${family})
endforeach()
