// Guards, conservation sums, state hash and snapshot of a particle store.
#include "particle_state.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "flumen/error.hpp"
#include "flumen/parallel.hpp"

namespace flumen {

std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k) {
    h ^= p[k];
    h *= 1099511628211ull;
  }
  return h;
}

template <int D>
std::string format_vec(const Vec<D>& v) {
  std::ostringstream os;
  os.precision(6);
  os << "(";
  for (int k = 0; k < D; ++k) os << (k ? ", " : "") << v[k];
  os << ")";
  return os.str();
}

std::string face_name(int face, int dimension) {
  const char axis = "xyz"[face / 2];
  return std::string(1, axis) + (face % 2 ? "_max" : "_min") +
         (face / 2 == dimension - 1 ? (face % 2 ? " (top)" : " (bottom)") : "");
}

template <int D>
void check_particles(const ParticleStore<D>& particles, const DomainBox<D>& domain,
                     const std::string& when, double dt, double h) {
  const auto x = particles.position();
  const auto u = particles.velocity();
  const auto rho = particles.density();
  const auto p = particles.pressure();
  const auto kind = particles.kind();
  const std::size_t n = particles.size();
  auto bad = [&](std::size_t i) {
    if (!std::isfinite(rho[i]) || !std::isfinite(p[i])) return true;
    if (kind[i] != kFluid) return false;
    for (int k = 0; k < D; ++k)
      if (!std::isfinite(x[i][k]) || !std::isfinite(u[i][k]) ||
          (domain.period[k] == 0 && (x[i][k] < domain.lo[k] || x[i][k] > domain.hi[k])))
        return true;
    return false;
  };
  const std::size_t first = reduce_first(n, bad);
  if (first == n) return;
  const std::size_t i = first;
  std::ostringstream os;
  os.precision(6);
  os << when << ": particle id " << particles.id()[i] << " ("
     << (kind[i] == kFluid ? "fluid" : "wall") << ") ";
  auto finite = [](const Vec<D>& v) { return v.allFinite(); };
  // where the particle is, when its position is still finite (to find it in the last frame)
  const std::string at = finite(x[i]) ? " at position " + format_vec<D>(x[i]) : "";
  if (!std::isfinite(rho[i]))
    os << "has non-finite density = " << rho[i] << at;
  else if (!std::isfinite(p[i]))
    os << "has non-finite pressure = " << p[i] << at;
  else if (!finite(x[i]))
    os << "has non-finite position = " << format_vec<D>(x[i]);
  else if (!finite(u[i]))
    os << "has non-finite velocity = " << format_vec<D>(u[i]) << at;
  else {
    int face = 0;
    for (int k = 0; k < D; ++k)
      if (domain.period[k] == 0 && (x[i][k] < domain.lo[k] || x[i][k] > domain.hi[k]))
        face = 2 * k + (x[i][k] > domain.hi[k]);
    const int k = face / 2;
    os << "left the domain through its closed " << face_name(face, D)
       << " face: position = " << format_vec<D>(x[i]) << ", "
       << "xyz"[k] << (face % 2 ? " > max = " : " < min = ")
       << (face % 2 ? domain.hi[k] : domain.lo[k]) << ", velocity = " << format_vec<D>(u[i]);
    const double step = u[i].norm() * dt;
    if (h > 0 && step < h) {
      // A particle that moved less than h in its step was thrown out by the flow (a
      // splash over an open tank), not by a blow-up.
      os << "; it moved " << step / h << " h in its last step: the flow carried it out, "
         << "not an instability. Enlarge the domain, or let fluid leave there: "
         << "\"domain\": {\"open\": [\"" << face_name(face, D).substr(0, 5) << "\"]}";
      throw SimulationError(os.str());
    }
  }
  os << "; the time step may be too large (dt = " << dt << " s) or the case unstable";
  throw SimulationError(os.str());
}

template <int D>
double fluid_mass(const ParticleStore<D>& particles) {
  double m = 0;
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.kind()[i] == kFluid) m += particles.mass()[i];
  return m;
}

template <int D>
double fluid_energy(const ParticleStore<D>& particles, const Vec<D>& gravity,
                    const EquationOfState& eos) {
  // E = sum m (|u|^2/2 - g.x + e(rho)) over fluid particles (docs/physics/conservation.md).
  const Vec<D>& g = gravity;
  double e = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind()[i] != kFluid) continue;
    const double m = particles.mass()[i];
    e += m * (0.5 * particles.velocity()[i].squaredNorm() - g.dot(particles.position()[i]) +
              eos.elastic_energy(particles.density()[i]));
  }
  return e;
}

template <int D>
std::vector<std::size_t> id_order(const ParticleStore<D>& particles) {
  std::vector<std::size_t> idx(particles.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) { return particles.id()[a] < particles.id()[b]; });
  return idx;
}

template <int D>
ParticleSnapshot particle_snapshot(const ParticleStore<D>& particles, double time) {
  ParticleSnapshot s;
  s.time = time;
  for (std::size_t i : id_order(particles)) {
    s.id.push_back(particles.id()[i]);
    s.kind.push_back(particles.kind()[i]);
    std::array<double, 3> x{0, 0, 0}, u{0, 0, 0};
    for (int k = 0; k < D; ++k)
      x[k] = particles.position()[i][k], u[k] = particles.velocity()[i][k];
    s.position.push_back(x);
    s.velocity.push_back(u);
    s.density.push_back(particles.density()[i]);
    s.pressure.push_back(particles.pressure()[i]);
    s.mass.push_back(particles.mass()[i]);
  }
  return s;
}

template <int D>
std::uint64_t state_hash(const ParticleStore<D>& particles) {
  const auto idx = id_order(particles);
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i : idx) {
    h = fnv1a(&particles.id()[i], sizeof(std::uint64_t), h);
    h = fnv1a(particles.position()[i].data(), sizeof(double) * D, h);
    h = fnv1a(particles.velocity()[i].data(), sizeof(double) * D, h);
    h = fnv1a(&particles.density()[i], sizeof(double), h);
  }
  return h;
}

#define FLUMEN_PARTICLE_STATE(D)                                                                   \
  template std::string format_vec<D>(const Vec<D>&);                                               \
  template void check_particles<D>(const ParticleStore<D>&, const DomainBox<D>&,                   \
                                   const std::string&, double, double);                            \
  template double fluid_mass<D>(const ParticleStore<D>&);                                          \
  template double fluid_energy<D>(const ParticleStore<D>&, const Vec<D>&, const EquationOfState&); \
  template std::uint64_t state_hash<D>(const ParticleStore<D>&);                                   \
  template ParticleSnapshot particle_snapshot<D>(const ParticleStore<D>&, double);
FLUMEN_PARTICLE_STATE(2)
FLUMEN_PARTICLE_STATE(3)

}  // namespace flumen
