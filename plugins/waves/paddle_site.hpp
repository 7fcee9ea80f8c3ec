// Where a wavemaker paddle stands in the scene at t = 0 and the water depth in front of it,
// read from the particles; and the ramped sine both paddles follow.
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "flumen/component.hpp"
#include "flumen/error.hpp"
#include "linear_wave_theory.hpp"
#include "waves.hpp"

namespace flumen::waves {

// The paddle pushes along +x, the first axis; the last axis points up (against gravity).
struct PaddleSite {
  double face = 0;    // x of the paddle's wet face (m): its particles' largest x + dp/2
  double lowest = 0;  // its particles' lowest height (m)
  double bed = 0;     // height of the bed in front of it (m)
  double depth = 0;   // still-water depth in front of it (m)
};

// The fluid column within 3 dp of the face gives the depth: its top and bottom particles
// lie dp/2 inside the water, so d = z_max - z_min + dp (a scene's fluid_box fills
// [bed, bed + d] with particle centres from bed + dp/2).
template <int D>
PaddleSite find_paddle_site(SetupContext<D>& s, std::uint32_t group, const std::string& object) {
  const auto& P = s.particles();
  const auto x = P.position();
  const auto kind = P.kind();
  const auto g = P.group();
  const double dp = s.constants().spacing;
  double face = -INFINITY, lowest = INFINITY;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (g[i] == group && kind[i] != kFluid) {
      face = std::max(face, x[i][0]);
      lowest = std::min(lowest, x[i][D - 1]);
    }
  if (!std::isfinite(face))
    throw InputError("/object: the object '" + object + "' has no wall particles to move");
  PaddleSite site;
  site.face = face + 0.5 * dp;
  site.lowest = lowest;
  double top = -INFINITY, bottom = INFINITY;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (kind[i] == kFluid && x[i][0] >= site.face && x[i][0] <= site.face + 3 * dp) {
      top = std::max(top, x[i][D - 1]);
      bottom = std::min(bottom, x[i][D - 1]);
    }
  if (std::isfinite(top)) {
    site.bed = bottom - 0.5 * dp;
    site.depth = top - bottom + dp;
  }
  return site;
}

// The wave a paddle makes: the still-water depth d at the paddle (`given`, else the site's),
// w = 2 pi / T and k from w^2 = g k tanh(kd) (docs/physics/waves.md 6.4). Throws naming
// the key when no water stands at the paddle or the scene has no gravity; `paddle` names
// it in the message ("paddle 'p'", "flap 'f'").
struct PaddleWave {
  double depth = 0, omega = 0, k = 0;
};
template <int D>
PaddleWave paddle_wave(SetupContext<D>& s, const PaddleSite& site, double given, double period,
                       const std::string& paddle) {
  PaddleWave w;
  w.depth = given > 0 ? given : site.depth;
  if (!(w.depth > 0))
    throw InputError("/depth: no water stands in front of the " + paddle +
                     " (within 3 dp of its face at x = " + format_number(site.face) +
                     " m); give the still-water depth");
  const double g = s.constants().template gravity_vector<D>().norm();
  if (!(g > 0)) throw InputError("/type: a wavemaker needs gravity (/fluid/gravity)");
  w.omega = 2 * std::numbers::pi / period;
  w.k = wave_number(w.omega, w.depth, g);
  return w;
}

// f = r(s) sin(w s) and its rate, with the ramp r = (1 - cos(pi s/T_r))/2 for s < T_r and
// 1 after (docs/physics/waves.md 6.5); zero for s <= 0.
struct RampedHarmonic {
  double value = 0, rate = 0, second_rate = 0;
};
inline RampedHarmonic ramped_harmonic(double s, double omega, double ramp) {
  if (s <= 0) return {};
  const double pi = std::numbers::pi;
  double r = 1, dr = 0, ddr = 0;
  if (ramp > 0 && s < ramp) {
    r = 0.5 * (1 - std::cos(pi * s / ramp));
    dr = 0.5 * pi / ramp * std::sin(pi * s / ramp);
    ddr = 0.5 * (pi / ramp) * (pi / ramp) * std::cos(pi * s / ramp);
  }
  const double sn = std::sin(omega * s), cs = std::cos(omega * s);
  return {r * sn, dr * sn + r * omega * cs,
          ddr * sn + 2 * dr * omega * cs - r * omega * omega * sn};
}

}  // namespace flumen::waves
