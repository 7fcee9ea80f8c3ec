// Tait equation of state: zero at rho0, inverse, sound speed, and de/drho = p/rho^2.
#include <gtest/gtest.h>

#include <cmath>

#include "flumen/plugin_catalog.hpp"

namespace flumen {
namespace {

std::unique_ptr<EquationOfState> make_tait(double c0, const SceneConstants& c,
                                           std::shared_ptr<LoadedLibrary>& lib) {
  static PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  lib = catalog.load(*catalog.find("eos.tait"));
  const auto* e = lib->registry.find("eos.tait");
  std::map<std::string, ParameterValue> values;
  for (const auto& s : e->info.schema) values[s.key] = s.default_value;
  values["sound_speed"] = c0;
  return e->make_eos(Parameters(values), c);
}

TEST(TaitEquationOfState, PressureInverseAndEnergy) {
  SceneConstants c;
  c.density = 1000;
  c.gravity = {0, -9.81, 0};
  c.fluid_height = 0.3;
  std::shared_ptr<LoadedLibrary> lib;
  const auto eos = make_tait(30.0, c, lib);
  const double B = 30.0 * 30.0 * 1000 / 7;
  EXPECT_DOUBLE_EQ(eos->pressure_of(1000), 0.0);
  EXPECT_NEAR(eos->pressure_of(1010), B * (std::pow(1.01, 7) - 1), 1e-9 * B);
  for (double rho : {990.0, 1000.0, 1003.0, 1030.0}) {
    EXPECT_NEAR(eos->density_of(eos->pressure_of(rho)), rho, 1e-10 * rho);
    EXPECT_NEAR(eos->sound_speed(rho), 30.0 * std::pow(rho / 1000, 3.0), 1e-12 * 30);
    // de/drho = p/rho^2 by central differences (docs/physics/diagnostics.md 9.4).
    const double d = 1e-3;
    const double fd = (eos->elastic_energy(rho + d) - eos->elastic_energy(rho - d)) / (2 * d);
    EXPECT_NEAR(fd, eos->pressure_of(rho) / (rho * rho), 1e-6 * (1 + std::abs(fd)));
  }
  EXPECT_NEAR(eos->elastic_energy(1000), 0.0, 1e-12);
}

TEST(TaitEquationOfState, AutomaticSoundSpeedGivesMachPointOne) {
  SceneConstants c;
  c.density = 1000;
  c.gravity = {0, -9.81, 0};
  c.fluid_height = 0.5;
  c.expected_speed = 1.0;  // below sqrt(g H) = 2.215 m/s
  std::shared_ptr<LoadedLibrary> lib;
  EXPECT_NEAR(make_tait(0.0, c, lib)->reference_sound_speed(), 10 * std::sqrt(9.81 * 0.5), 1e-12);
  c.expected_speed = 4.0;  // above sqrt(g H)
  EXPECT_NEAR(make_tait(0.0, c, lib)->reference_sound_speed(), 40.0, 1e-12);
}

}  // namespace
}  // namespace flumen
