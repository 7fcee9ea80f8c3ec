// Edge formula of docs/physics/boundaries.md 5d.1 for polygons (checked in
// docs/physics/verify/sa3d.py).
#include "semi_analytic_wendland3d.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace flumen::semi_analytic {
namespace {

constexpr double kSigma3 = 21.0 / (16.0 * std::numbers::pi);

// P(q) = int_q^2 t w(t) dt and R(q) = int_q^2 Q(t)/t^2 dt, Q(q) = int_q^2 t^2 w(t) dt, for
// w(q) = (1 - q/2)^4 (1 + 2q) (dimensionless, h = 1); both vanish for q >= 2.
double P(double q) {
  if (q >= 2) return 0;
  const double q2 = q * q;
  return 2.0 / 7.0 +
         q2 * (-0.5 + q2 * (5.0 / 8.0 + q * (-0.5 + q * (5.0 / 32.0 + q * (-1.0 / 56.0)))));
}
double R(double q) {
  if (q >= 2) return 0;
  const double q2 = q * q;
  return 4.0 / 21.0 / q - 2.0 / 7.0 +
         q2 * (1.0 / 6.0 +
               q2 * (-1.0 / 8.0 + q * (1.0 / 12.0 + q * (-5.0 / 224.0 + q * (1.0 / 448.0)))));
}

// 12-point Gauss-Legendre nodes and weights on [-1, 1] (8 points leave errors of 5e-6).
constexpr int kPoints = 12;
constexpr double kNode[kPoints] = {-0.9815606342467192, -0.9041172563704748, -0.7699026741943047,
                                   -0.5873179542866175, -0.3678314989981802, -0.1252334085114689,
                                   0.1252334085114689,  0.3678314989981802,  0.5873179542866175,
                                   0.7699026741943047,  0.9041172563704748,  0.9815606342467192};
constexpr double kWeight[kPoints] = {0.0471753363865120, 0.1069393259953189, 0.1600783285433461,
                                     0.2031674267230656, 0.2334925365383546, 0.2491470458134027,
                                     0.2491470458134027, 0.2334925365383546, 0.2031674267230656,
                                     0.1600783285433461, 0.1069393259953189, 0.0471753363865120};

}  // namespace

// With P_0 the foot of the particle on the plane, delta its (dimensionless) height, rho
// the in-plane distance from P_0: an integrand F(sqrt(delta^2 + rho^2)) over the polygon
// is theta_P F(delta) minus, per edge (signed distance rho_e from P_0, coordinate tau along
// it), int F(sqrt(delta^2 + rho_e^2 + tau^2)) rho_e / (rho_e^2 + tau^2) dtau over the part
// inside the support; with tau = |rho_e| tan(phi) it is sign(rho_e) int F(...) dphi, smooth
// in phi, by 12-point Gauss-Legendre. G = sigma3/h [...] with
// F = P, Gamma = sigma3 delta [...] with F = R.
PolygonIntegrals polygon_integrals(const Eigen::Vector3d* v, int n, const Eigen::Vector3d& normal,
                                   const Eigen::Vector3d& x, double h, bool with_volume,
                                   bool with_moment) {
  PolygonIntegrals out;
  const double inv_h = 1.0 / h;
  const double delta = (x - v[0]).dot(normal) * inv_h;
  if (delta <= 0 || delta >= 2) return out;
  const Eigen::Vector3d foot = x * inv_h - delta * normal;
  const double rho_max2 = 4 - delta * delta;
  double theta = 0, edge_p = 0, edge_r = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d a = v[k] * inv_h - foot, b = v[(k + 1) % n] * inv_h - foot;
    const Eigen::Vector3d t = (b - a).normalized();
    const double rho_e = a.dot(t.cross(normal));  // outward in-plane edge normal t x n
    const double abs_rho = std::abs(rho_e);
    if (abs_rho < 1e-12) continue;  // P_0 on the edge line: no contribution
    const double sign = rho_e > 0 ? 1.0 : -1.0;
    const double t0 = a.dot(t), t1 = b.dot(t);
    theta += sign * (std::atan(t1 / abs_rho) - std::atan(t0 / abs_rho));
    if (rho_e * rho_e >= rho_max2) continue;
    const double L = std::sqrt(rho_max2 - rho_e * rho_e);
    const double c0 = std::clamp(t0, -L, L), c1 = std::clamp(t1, -L, L);
    if (c1 <= c0) continue;
    if (with_moment) {
      // int rho_vec w dA = -sum_e n_e int_e P(q) dl (divergence theorem, grad_rho(-P) =
      // rho_vec w), by Gauss-Legendre in tau.
      const double m = 0.5 * (c0 + c1), hw = 0.5 * (c1 - c0);
      double sp = 0;
      for (int g = 0; g < kPoints; ++g) {
        const double tau = m + hw * kNode[g];
        sp += kWeight[g] * P(std::sqrt(delta * delta + rho_e * rho_e + tau * tau));
      }
      out.moment -= (hw * sp) * t.cross(normal);
    }
    const double phi0 = std::atan(c0 / abs_rho), phi1 = std::atan(c1 / abs_rho);
    const double mid = 0.5 * (phi0 + phi1), half = 0.5 * (phi1 - phi0);
    double sp = 0, sr = 0;
    for (int g = 0; g < kPoints; ++g) {
      const double cs = std::cos(mid + half * kNode[g]);
      const double q = std::sqrt(delta * delta + rho_e * rho_e / (cs * cs));
      sp += kWeight[g] * P(q);
      if (with_volume) sr += kWeight[g] * R(q);
    }
    edge_p += sign * half * sp;
    edge_r += sign * half * sr;
  }
  out.surface = kSigma3 * inv_h * (theta * P(delta) - edge_p);
  out.moment *= kSigma3;
  if (with_volume) out.volume = kSigma3 * delta * (theta * R(delta) - edge_r);
  return out;
}

int clip_polygon(const Eigen::Vector3d* v, int n, const Eigen::Vector3d& c, double bound,
                 Eigen::Vector3d* out) {
  // Sutherland-Hodgman against one plane.
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d& p = v[k];
    const Eigen::Vector3d& q = v[(k + 1) % n];
    const double sp = c.dot(p) - bound, sq = c.dot(q) - bound;
    if (sp >= 0) out[m++] = p;
    if ((sp >= 0) != (sq >= 0)) out[m++] = p + (sp / (sp - sq)) * (q - p);
  }
  return m >= 3 ? m : 0;
}

}  // namespace flumen::semi_analytic
