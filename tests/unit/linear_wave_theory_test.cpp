// Linear wave and wavemaker theory of the wave plugins (docs/physics/waves.md 6.4-6.7)
// against the closed forms and the reference table of Biesel's transfer functions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../../plugins/waves/linear_wave_theory.hpp"

namespace flumen::waves {
namespace {

// omega^2 = g k tanh(kd) holds to 1e-12 from shallow to deep water.
TEST(LinearWaveTheory, WaveNumberSolvesTheDispersionRelation) {
  const double g = 9.81;
  for (double depth : {0.1, 0.5, 3.0})
    for (double T : {0.3, 0.7, 1.0, 1.6254, 3.0, 10.0, 60.0}) {
      const double omega = 2 * M_PI / T, k = wave_number(omega, depth, g);
      EXPECT_NEAR(g * k * std::tanh(k * depth) / (omega * omega), 1.0, 1e-12)
          << "d = " << depth << ", T = " << T;
    }
  // The flume: kd = 1 at d = 0.5 m for T = 1.6254 s (to the 4 digits of T).
  EXPECT_NEAR(wave_number(2 * M_PI / 1.6254, 0.5, g) * 0.5, 1.0, 1e-4);
}

// Group velocity: the shallow limit sqrt(g d) and the deep limit c/2.
TEST(LinearWaveTheory, GroupVelocityHasItsLimits) {
  const double g = 9.81, d = 0.5;
  const double w_shallow = 0.01, k_shallow = wave_number(w_shallow, d, g);
  EXPECT_NEAR(group_velocity(w_shallow, k_shallow, d) / std::sqrt(g * d), 1.0, 1e-4);
  const double w_deep = 20, k_deep = wave_number(w_deep, d, g);
  EXPECT_NEAR(group_velocity(w_deep, k_deep, d) / (0.5 * w_deep / k_deep), 1.0, 1e-6);
}

// H/S0 of the piston and of the bottom-hinged flap against the table of
// analytic_wavemaker_biesel_transfer.csv (8 digits) for kd = 0.05 to 3 and beyond.
TEST(LinearWaveTheory, TransferFunctionsMatchTheReferenceTable) {
  // (a path, not std::string + literal: GCC 12 warns falsely on the concatenation at -O1)
  std::ifstream in(std::filesystem::path(FLUMEN_TEST_DATA_DIR) /
                   "analytic_wavemaker_biesel_transfer.csv");
  ASSERT_TRUE(in) << "missing tests/data/analytic_wavemaker_biesel_transfer.csv";
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'k') continue;
    std::stringstream row(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_GE(v.size(), 3u);
    EXPECT_NEAR(piston_height_to_stroke(v[0]), v[1], 1e-7) << "kd = " << v[0];
    EXPECT_NEAR(flap_height_to_stroke(v[0], 0.0), v[2], 1e-7) << "kd = " << v[0];
    ++rows;
  }
  EXPECT_GE(rows, 30);
}

// A flap hinged at height l: l -> 0 is the bottom-hinged flap; the transfer function
// falls as the hinge rises (less of the water column moves) and stays below the piston's.
TEST(LinearWaveTheory, RaisedHingeTransfersLess) {
  for (double kd : {0.3, 1.0, 2.0}) {
    EXPECT_NEAR(flap_height_to_stroke(kd, 1e-9), flap_height_to_stroke(kd, 0.0), 1e-8);
    double previous = piston_height_to_stroke(kd);
    for (double l : {0.0, 0.2, 0.5, 0.8}) {
      const double r = flap_height_to_stroke(kd, l);
      EXPECT_LT(r, previous) << "kd = " << kd << ", l/d = " << l;
      previous = r;
    }
  }
}

// Madsen's amplitude scales as H^2; at kd = 1, 0.06 m waves in 0.5 m of water, by hand:
// H^2/(32 d) = 2.25e-4 m; 3 cosh 1/sinh^3 1 = 2.852; 2/m1 = 2.0371 -> A2 = 1.834e-4 m.
TEST(LinearWaveTheory, MadsenSecondOrderAmplitude) {
  const double k = 2.0, d = 0.5;
  EXPECT_NEAR(madsen_second_order_amplitude(0.06, k, d), 1.834e-4, 0.002e-4);
  EXPECT_NEAR(madsen_second_order_amplitude(0.12, k, d) / madsen_second_order_amplitude(0.06, k, d),
              4.0, 1e-12);
}

}  // namespace
}  // namespace flumen::waves
