// Semi-analytic wall integrals (2D Wendland C2) against brute-force values of PHYSICS.md 5d.1.
#include <gtest/gtest.h>

#include <cmath>

#include "../plugins/boundaries/semi_analytic_wendland2d.hpp"

namespace flumen::semi_analytic {
namespace {

TEST(SemiAnalytic2D, FlatWallAndCornerMatchBruteForce) {
  // gamma = 1 - Gamma for a long flat wall, and for a 90-degree corner (two walls), with the
  // brute-force area integrals of docs/verify/sa2d.py (which agree to 2e-6).
  for (double h : {1.0, 0.013}) {
    EXPECT_NEAR(1 - segment_volume_integral(0.5 * h, -10 * h, 10 * h, h), 0.823497, 2e-6);
    EXPECT_NEAR(1 - segment_volume_integral(1.0 * h, -10 * h, 10 * h, h), 0.971491, 2e-6);
    // Particle at (0.6, 0.9) h; floor y = 0 for x > 0, wall x = 0 for y > 0.
    const double gamma = 1 - segment_volume_integral(0.9 * h, -0.6 * h, 10 * h, h) -
                         segment_volume_integral(0.6 * h, -10 * h, 0.9 * h, h);
    EXPECT_NEAR(gamma, 0.828060, 3e-6);
  }
}

TEST(SemiAnalytic2D, ParticleOnAWallSeesHalfItsSupport) {
  // The k = 0 term is the subtended angle over 2 pi: gamma -> 1/2 as delta -> 0.
  EXPECT_NEAR(segment_volume_integral(1e-9, -5, 5, 1.0), 0.5, 1e-8);
  EXPECT_EQ(segment_volume_integral(2.0, -5, 5, 1.0), 0.0);  // beyond the support
}

TEST(SemiAnalytic2D, SurfaceIntegralIsTheGradientOfGamma) {
  // d gamma / d delta = G_as for a flat wall (PHYSICS.md 5d.1: 0.25359472 at delta = 0.8 h).
  for (double h : {1.0, 0.02}) {
    const double d = 0.8 * h, e = 1e-6 * h;
    const double fd = (segment_volume_integral(d - e, -10 * h, 10 * h, h) -
                       segment_volume_integral(d + e, -10 * h, 10 * h, h)) /
                      (2 * e);
    const double g = segment_surface_integral(d, -10 * h, 10 * h, h);
    EXPECT_NEAR(g, fd, 1e-6 * std::abs(fd));
    EXPECT_NEAR(g * h, 0.25359472, 1e-7);
  }
}

}  // namespace
}  // namespace flumen::semi_analytic
