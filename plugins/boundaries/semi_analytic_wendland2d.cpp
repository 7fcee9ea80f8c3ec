// Closed forms of docs/physics/boundaries.md 5d.1 (generated and checked in
// docs/physics/verify/sa2d.py).
#include "semi_analytic_wendland2d.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace flumen::semi_analytic {
namespace {

constexpr double kSigma2 = 7.0 / (4.0 * std::numbers::pi);
// w(q) = (1 - q/2)^4 (1 + 2q) = 1 - 5/2 q^2 + 5/2 q^3 - 15/16 q^4 + 1/8 q^5.
constexpr double kW[6] = {1.0, 0.0, -2.5, 2.5, -15.0 / 16.0, 1.0 / 8.0};
// P(q) = int_q^2 t w(t) dt = 2/7 - q^2/2 + 5/8 q^4 - q^5/2 + 5/32 q^6 - q^7/56.
constexpr double kP[8] = {2.0 / 7.0, 0.0, -0.5, 0.0, 5.0 / 8.0, -0.5, 5.0 / 32.0, -1.0 / 56.0};

// J_n(tau; d) = int (d^2 + tau^2)^(n/2) dtau, by the recursion
// J_n = [tau (d^2 + tau^2)^(n/2) + n d^2 J_{n-2}] / (n + 1), J_-2 = atan(tau/d)/d, J_-1 =
// asinh(tau/d).
double J(int n, double tau, double d) {
  if (n == -2) return std::atan(tau / d) / d;
  if (n == -1) return std::asinh(tau / d);
  return (tau * std::pow(d * d + tau * tau, 0.5 * n) + n * d * d * J(n - 2, tau, d)) / (n + 1);
}

// Clips [t0, t1] to the part of the line inside the support, |tau| <= sqrt(4 - d^2).
bool clip(double d, double& t0, double& t1) {
  if (d >= 2) return false;
  const double L = std::sqrt(4 - d * d);
  t0 = std::clamp(t0, -L, L);
  t1 = std::clamp(t1, -L, L);
  return t1 > t0;
}

}  // namespace

double segment_volume_integral(double delta, double t0, double t1, double h) {
  double d = delta / h, a = t0 / h, b = t1 / h;
  if (!clip(d, a, b)) return 0;
  double s = 0;
  for (int k = 0; k < 8; ++k)
    if (kP[k] != 0) s += kP[k] * (J(k - 2, b, d) - J(k - 2, a, d));
  return kSigma2 * d * s;
}

double segment_surface_integral(double delta, double t0, double t1, double h) {
  double d = delta / h, a = t0 / h, b = t1 / h;
  if (!clip(d, a, b)) return 0;
  double s = 0;
  for (int k = 0; k < 6; ++k)
    if (kW[k] != 0) s += kW[k] * (J(k, b, d) - J(k, a, d));
  return kSigma2 * s / h;
}

double segment_first_moment(double delta, double t0, double t1, double h) {
  auto P = [](double q) {
    if (q >= 2) return 0.0;
    double s = 0, qk = 1;
    for (int k = 0; k < 8; ++k, qk *= q) s += kP[k] * qk;
    return s;
  };
  const double d = delta / h;
  return kSigma2 * (P(std::hypot(d, t0 / h)) - P(std::hypot(d, t1 / h)));
}

}  // namespace flumen::semi_analytic
