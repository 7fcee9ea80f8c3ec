// Equations of state: pressure from density, in batches.
#pragma once

#include <span>

namespace flumen {

// Closes the weakly compressible system: p(rho), its inverse, sound speed and the
// elastic energy e(rho) = integral of p/rho^2 from rho0 (for energy diagnostics).
class EquationOfState {
 public:
  virtual ~EquationOfState() = default;
  virtual void pressure(std::span<const double> density, std::span<double> pressure) const = 0;
  virtual double pressure_of(double density) const = 0;
  virtual double density_of(double pressure) const = 0;
  virtual double sound_speed(double density) const = 0;
  virtual double reference_sound_speed() const = 0;
  virtual double reference_density() const = 0;
  virtual double elastic_energy(double density) const = 0;
};

}  // namespace flumen
