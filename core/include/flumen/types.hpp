// Basic numeric types and scene-wide constants shared by the core and plugins.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>

namespace flumen {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// What a particle is; groups are told apart by this column.
enum class ParticleKind : std::uint8_t { fluid = 0, wall = 1 };

inline constexpr std::uint8_t kFluid = static_cast<std::uint8_t>(ParticleKind::fluid);
inline constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleKind::wall);

// Constants of a scene, known before any component is constructed (SI units).
struct SceneConstants {
  int dimension = 2;
  double spacing = 0;                      // dp, initial particle spacing (m)
  double smoothing_length = 0;             // h (m)
  double support_radius = 0;               // kappa h (m), from the kernel
  double density = 1000;                   // rho0, reference density (kg/m^3)
  std::array<double, 3> gravity{0, 0, 0};  // (m/s^2); the last used axis points up
  double fluid_height = 0;                 // largest water depth or fall height in the scene (m)
  double expected_speed = 0;               // largest flow speed the scene expects (m/s)
  // Period of the domain along each axis (m); 0 where the axis is not periodic.
  std::array<double, 3> period{0, 0, 0};
  // The box the particles must stay in (/domain, m).
  std::array<double, 3> domain_min{0, 0, 0}, domain_max{0, 0, 0};

  // True when the point p lies in the domain box (closed).
  template <int D>
  bool in_domain(const Vec<D>& p) const {
    for (int k = 0; k < D; ++k)
      if (p[k] < domain_min[k] || p[k] > domain_max[k]) return false;
    return true;
  }

  template <int D>
  Vec<D> gravity_vector() const {
    Vec<D> g;
    for (int k = 0; k < D; ++k) g[k] = gravity[k];
    return g;
  }
  bool periodic() const { return period[0] > 0 || period[1] > 0 || period[2] > 0; }
  // The nearest periodic image of a displacement d = x_a - x_b (minimum image
  // convention); unchanged along non-periodic axes. For point queries; neighbour
  // pairs carry their image (NeighbourList::displacement).
  template <int D>
  void minimum_image(Vec<D>& d) const {
    for (int k = 0; k < D; ++k)
      if (period[k] > 0) d[k] -= period[k] * std::nearbyint(d[k] / period[k]);
  }
};

}  // namespace flumen
