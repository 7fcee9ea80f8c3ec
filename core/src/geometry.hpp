// Particles from the scene's geometry list: boxes, 2D polygons and polylines, STL meshes.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flumen/equation_of_state.hpp"
#include "flumen/particle_store.hpp"
#include "flumen/scene.hpp"
#include "flumen/wall_surface.hpp"
#include "stl_mesh.hpp"

namespace flumen {

struct GeometryObject {
  std::string
      type;  // fluid_box, fluid_polygon, fluid_mesh, wall_box, wall_block, wall_polyline, wall_mesh
  std::string path;  // JSON pointer in the scene, for messages
  std::string name;  // unique; particles of object k carry group k
  Parameters params;
  bool fluid = false;
  bool sediment = false;       // a fluid object of "phase": "sediment"
  double rest_density = 0;     // its "density" (kg/m^3); 0: the scene's fluid.density
  std::vector<double> lo, hi;  // bounding box
  std::vector<Triangle> mesh;  // for *_mesh objects
};

// A wall_block's turn about its centre, (min + max)/2: 2D `angle` (degrees,
// counter-clockwise), 3D `angle` about `axis`; the identity when angle is 0. Its
// particles and faces are those of the unturned block, turned.
template <int D>
Eigen::Matrix<double, D, D> block_rotation(const GeometryObject& block);
template <int D>
Vec<D> block_centre(const GeometryObject& block);

// Validates /geometry (each object against its schema, meshes read and checked:
// degenerate triangles, a fluid mesh that is not closed); no particles yet.
std::vector<GeometryObject> parse_geometry(const Scene& scene);

// Largest water depth (top minus bottom of the fluid objects, along the up axis).
double fluid_height(const std::vector<GeometryObject>& objects, int dimension);

// An estimate of the particles build_particles will make, from the objects alone (no
// particle is made): the lattice points of each fluid or block bounding box, the wall
// layers around each box, along each polyline and over each mesh's area. It errs high
// (bounding boxes), so that a guard on it refuses before memory runs out.
double estimate_particle_count(const std::vector<GeometryObject>& objects, double spacing,
                               int dimension, int default_layers);

// The name of the column of rest densities that a scene with fluid objects of more than
// one rest density has (and only such a scene): rho_k of each particle (kg/m^3).
inline constexpr const char* kRestDensityField = "rest_density";

// Creates the particles: fluid on the lattice (i + 1/2) dp of each object's bounding
// box, kept where inside the object, with hydrostatic density rho(z) = EOS^-1(rho0 |g|
// (top - z)) when asked; walls in `layers` layers at (k + 1/2) dp behind their fluid-side
// face. Mass rho0 dp^d for all. Throws when a fluid particle lies within dp/2 of a wall
// particle (fluid overlapping a wall), naming both objects.
// When fluid objects have rest densities rho_k other than rho0 (a sediment under water),
// a particle's mass is rho_k dp^d, the column "rest_density" holds rho_k, and the
// hydrostatic pressure is integrated down each lattice column through all the fluid
// above, p = g sum rho_k dz, with rho = (rho_k/rho0) EOS^-1(p rho0/rho_k).
template <int D>
void build_particles(const std::vector<GeometryObject>& objects, const SceneConstants& constants,
                     const EquationOfState& eos, int default_layers, ParticleStore<D>& particles);

// The fluid-side surfaces of the wall objects, cut into elements of about dp: box faces
// (without the top when open), block faces, polyline segments, mesh triangles (split
// until no edge exceeds 1.5 dp), each with its unit normal into the fluid.
template <int D>
std::vector<WallSurface<D>> build_wall_surfaces(const std::vector<GeometryObject>& objects,
                                                double spacing);

}  // namespace flumen
