// Particles from the scene's geometry list: fluid blocks and wall boxes on a lattice.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flumen/equation_of_state.hpp"
#include "flumen/particle_store.hpp"
#include "flumen/scene.hpp"

namespace flumen {

struct GeometryObject {
  std::string type;  // fluid_box | wall_box
  std::string path;  // JSON pointer in the scene, for messages
  std::string name;  // unique; particles of object k carry group k
  Parameters params;
};

// Validates /geometry (each object against its schema); no particles yet.
std::vector<GeometryObject> parse_geometry(const Scene& scene);

// Largest water depth (top minus bottom of the fluid blocks, along the up axis).
double fluid_height(const std::vector<GeometryObject>& objects, int dimension);

// Creates the particles: fluid at (i + 1/2) dp from each block's lower corner, with
// hydrostatic density rho(z) = EOS^-1(rho0 |g| (H - z)) when asked; walls as
// `layers` lattice layers outside the inner box. Mass rho0 dp^d for all.
template <int D>
void build_particles(const std::vector<GeometryObject>& objects, const SceneConstants& constants,
                     const EquationOfState& eos, int default_layers, ParticleStore<D>& particles);

}  // namespace flumen
