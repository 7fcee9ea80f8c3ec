#include "linear_wave_theory.hpp"

#include <cmath>

namespace flumen::waves {

double wave_number(double omega, double depth, double g) {
  // Fenton & McKee (1990): k0 d = (omega^2 d / g) coth((omega^2 d/g)^(3/4))^(2/3), within
  // 1.5 % everywhere; Newton on f(k) = g k tanh(kd) - omega^2 then gains ~ 3 digits a step.
  const double k_deep = omega * omega / g;
  const double x = k_deep * depth;
  double k = k_deep * std::pow(1.0 / std::tanh(std::pow(x, 0.75)), 2.0 / 3.0);
  for (int it = 0; it < 50; ++it) {
    const double t = std::tanh(k * depth);
    const double f = g * k * t - omega * omega;
    const double df = g * t + g * k * depth * (1 - t * t);
    const double step = f / df;
    k -= step;
    if (std::abs(step) <= 1e-15 * k) break;
  }
  return k;
}

double group_velocity(double omega, double k, double depth) {
  const double kd2 = 2 * k * depth;
  return omega / (2 * k) * (1 + kd2 / std::sinh(kd2));
}

double piston_height_to_stroke(double kd) {
  const double s = std::sinh(kd);
  return 4 * s * s / (std::sinh(2 * kd) + 2 * kd);
}

double flap_height_to_stroke(double kd, double hinge_fraction) {
  const double l = hinge_fraction;  // l/d
  const double kl = kd * l;
  const double profile = std::sinh(kd) - (std::cosh(kd) - std::cosh(kl)) / (kd * (1 - l));
  return 4 * std::sinh(kd) / (std::sinh(2 * kd) + 2 * kd) * profile;
}

double madsen_second_order_amplitude(double height, double k, double depth) {
  const double kd = k * depth, s = std::sinh(kd);
  const double m1 = piston_height_to_stroke(kd);
  return height * height / (32 * depth) * (3 * std::cosh(kd) / (s * s * s) - 2 / m1);
}

}  // namespace flumen::waves
