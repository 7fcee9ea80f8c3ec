// Whole-state checks and figures of the particles: guards, conservation sums, hashes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "flumen/equation_of_state.hpp"
#include "flumen/particle_store.hpp"
#include "flumen/simulation.hpp"
#include "flumen/types.hpp"

namespace flumen {

// "(x, y[, z])" with six significant digits.
template <int D>
std::string format_vec(const Vec<D>& v);

// The box the fluid must stay in, and the periodic axes (period[k] > 0) it wraps across.
template <int D>
struct DomainBox {
  Vec<D> lo, hi;
  std::array<double, 3> period{0, 0, 0};
  // Faces through which fluid may leave (domain.open): 2 k is the min face of axis k,
  // 2 k + 1 its max face.
  std::array<bool, 6> open{};
};

// "x_min", "x_max", "y_min", ...: the name of face f (2 k + side) of a D-dimensional box;
// the up axis's faces are also "bottom" and "top" (read_open_faces accepts both).
std::string face_name(int face, int dimension);

// Throws SimulationError naming `when`, the particle id and the field of the first
// particle (in store order) with a non-finite density or pressure, or (fluid only) a
// non-finite position or velocity or a position outside the domain.
// A fluid particle outside a closed face is named with the face; when it moved less than
// a smoothing length `h` in its last step it was thrown out, not blown out, and the
// message says so instead of blaming the time step.
template <int D>
void check_particles(const ParticleStore<D>& particles, const DomainBox<D>& domain,
                     const std::string& when, double dt, double h);

// Sum of the fluid particles' masses (kg; per metre of span in 2D).
template <int D>
double fluid_mass(const ParticleStore<D>& particles);

// E = sum over fluid of m (|u|^2/2 - g.x + e(rho)) (docs/physics/conservation.md).
template <int D>
double fluid_energy(const ParticleStore<D>& particles, const Vec<D>& gravity,
                    const EquationOfState& eos);

// FNV-1a of id, position, velocity and density in id order: equal for any thread count.
template <int D>
std::uint64_t state_hash(const ParticleStore<D>& particles);

// The particle state in id order, vectors padded to 3 components.
template <int D>
ParticleSnapshot particle_snapshot(const ParticleStore<D>& particles, double time);

}  // namespace flumen
