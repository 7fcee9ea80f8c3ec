// Analysis of wave-gauge records for the wave-flume tests (docs/physics/waves.md 6.10): the
// measuring window, the least-squares harmonic fit, zero-up-crossing heights, the wave
// number from two gauges and the Goda & Suzuki (1976) separation of incident and reflected
// waves. tools/waves/wave_analysis.py does the same for the plots.
#pragma once

#include <cmath>
#include <complex>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace flumen::test {

struct GaugeRecord {
  std::vector<double> t, eta;
};

inline GaugeRecord read_gauge(const std::string& path) {
  GaugeRecord r;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // t,eta
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string a, b;
    std::getline(row, a, ',');
    std::getline(row, b, ',');
    r.t.push_back(std::stod(a));
    r.eta.push_back(std::stod(b));
  }
  return r;
}

inline GaugeRecord window(const GaugeRecord& g, double t0, double t1) {
  GaugeRecord w;
  for (std::size_t i = 0; i < g.t.size(); ++i)
    if (g.t[i] >= t0 && g.t[i] <= t1) w.t.push_back(g.t[i]), w.eta.push_back(g.eta[i]);
  return w;
}

// eta = a + s (t - tm) + sum_{n=1..N} (b_n cos n w t + c_n sin n w t), least squares; the
// complex amplitude of harmonic n is Z_n = b_n - i c_n (eta_n = Re Z_n e^{i n w t}).
struct HarmonicFit {
  double mean = 0, trend = 0;
  std::vector<std::complex<double>> z;  // z[n - 1]
  double height(int n = 1) const { return 2 * std::abs(z[n - 1]); }
};

inline HarmonicFit harmonic_fit(const GaugeRecord& g, double omega, int harmonics = 2) {
  const auto m = static_cast<Eigen::Index>(g.t.size());
  const int cols = 2 + 2 * harmonics;
  double tm = 0;
  for (double t : g.t) tm += t / double(m);
  Eigen::MatrixXd A(m, cols);
  Eigen::VectorXd y(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double t = g.t[i];
    A(i, 0) = 1, A(i, 1) = t - tm;
    for (int n = 1; n <= harmonics; ++n) {
      A(i, 2 * n) = std::cos(n * omega * t);
      A(i, 2 * n + 1) = std::sin(n * omega * t);
    }
    y[i] = g.eta[i];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(y);
  HarmonicFit f;
  f.mean = c[0], f.trend = c[1];
  for (int n = 1; n <= harmonics; ++n) f.z.emplace_back(c[2 * n], -c[2 * n + 1]);
  return f;
}

// Mean crest-to-trough height of the whole waves between zero-up-crossings of the record
// with its linear trend removed; count the number of waves.
struct CrossingHeights {
  double mean = NAN;
  int count = 0;
};
inline CrossingHeights zero_up_crossing_height(const GaugeRecord& g) {
  const std::size_t m = g.t.size();
  double st = 0, se = 0, stt = 0, ste = 0;
  for (std::size_t i = 0; i < m; ++i)
    st += g.t[i], se += g.eta[i], stt += g.t[i] * g.t[i], ste += g.t[i] * g.eta[i];
  const double slope = (m * ste - st * se) / (m * stt - st * st), icpt = (se - slope * st) / m;
  std::vector<double> e(m);
  for (std::size_t i = 0; i < m; ++i) e[i] = g.eta[i] - icpt - slope * g.t[i];
  std::vector<std::size_t> up;
  for (std::size_t i = 0; i + 1 < m; ++i)
    if (e[i] < 0 && e[i + 1] >= 0) up.push_back(i);
  CrossingHeights h;
  double sum = 0;
  for (std::size_t w = 0; w + 1 < up.size(); ++w) {
    double hi = -INFINITY, lo = INFINITY;
    for (std::size_t i = up[w]; i <= up[w + 1]; ++i)
      hi = std::max(hi, e[i]), lo = std::min(lo, e[i]);
    sum += hi - lo;
    ++h.count;
  }
  if (h.count > 0) h.mean = sum / h.count;
  return h;
}

// The wave number from the first harmonics of two gauges at x1 < x2 (an incident wave has
// Z ~ e^{-ikx}), on the 2 pi branch nearest k_theory.
inline double measured_wave_number(std::complex<double> z1, std::complex<double> z2, double x1,
                                   double x2, double k_theory) {
  const double dphi = std::arg(z1) - std::arg(z2), dx = x2 - x1;
  const double n = std::round((k_theory * dx - dphi) / (2 * std::numbers::pi));
  return (dphi + 2 * std::numbers::pi * n) / dx;
}

// Goda & Suzuki (1976): Z(x) = a_I e^{-i k x} + a_R e^{i k x} at two gauges; more generally
// two waves of wave numbers ka and kb: Z(x) = A e^{-i ka x} + B e^{-i kb x} (kb = -k for the
// reflected wave; kb = the free second harmonic's wave number to split it from the bound one).
struct TwoWaves {
  std::complex<double> a, b;
};
inline TwoWaves separate_waves(std::complex<double> z1, std::complex<double> z2, double x1,
                               double x2, double ka, double kb) {
  using C = std::complex<double>;
  const C i(0, 1);
  const C m11 = std::exp(-i * ka * x1), m12 = std::exp(-i * kb * x1);
  const C m21 = std::exp(-i * ka * x2), m22 = std::exp(-i * kb * x2);
  const C det = m11 * m22 - m12 * m21;
  return {(z1 * m22 - m12 * z2) / det, (m11 * z2 - m21 * z1) / det};
}

// The same over any number of gauges, by least squares: Z(x_g) = A e^{-i ka x_g} + B e^{-i kb x_g}.
inline TwoWaves separate_waves(const std::vector<std::complex<double>>& z,
                               const std::vector<double>& x, double ka, double kb) {
  using C = std::complex<double>;
  const C i(0, 1);
  const auto n = static_cast<Eigen::Index>(z.size());
  Eigen::MatrixXcd M(n, 2);
  Eigen::VectorXcd y(n);
  for (Eigen::Index g = 0; g < n; ++g) {
    M(g, 0) = std::exp(-i * ka * x[g]);
    M(g, 1) = std::exp(-i * kb * x[g]);
    y[g] = z[g];
  }
  const Eigen::VectorXcd ab = M.colPivHouseholderQr().solve(y);
  return {ab[0], ab[1]};
}

// The second harmonic at several gauges split into the part bound to the first harmonic
// and a free wave: Z2(x) = beta Z1(x)^2 + F e^{-i k2 x}, least squares for beta and F. The
// bound part follows the measured first harmonic (its decay and its wave number, which
// the resolution shifts by a few per cent), which a fixed wave number 2k would not.
inline TwoWaves bound_and_free(const std::vector<std::complex<double>>& z1,
                               const std::vector<std::complex<double>>& z2,
                               const std::vector<double>& x, double k2) {
  const std::complex<double> i(0, 1);
  const auto n = static_cast<Eigen::Index>(z1.size());
  Eigen::MatrixXcd M(n, 2);
  Eigen::VectorXcd y(n);
  for (Eigen::Index g = 0; g < n; ++g) {
    M(g, 0) = z1[g] * z1[g];
    M(g, 1) = std::exp(-i * k2 * x[g]);
    y[g] = z2[g];
  }
  const Eigen::VectorXcd c = M.colPivHouseholderQr().solve(y);
  return {c[0] * z1[0] * z1[0], c[1]};  // the bound part at the first gauge, F
}

}  // namespace flumen::test
