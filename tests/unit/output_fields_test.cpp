// What a run writes for its user: the object of each particle and chosen plugin fields in
// the frames, and scene edits from the command line (--set appending to a list).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "test_support.hpp"

namespace flumen {
namespace {

using test::run_flumen;

// The coarse dam break (200 fluid particles in object 0, the tank is object 1), two frames.
nlohmann::json coarse_dambreak() {
  auto s = test::dambreak_scene();
  s["discretisation"]["spacing"] = 0.0146;
  s["run"]["end_time"] = 0.01;
  s["output"]["frame_interval"] = 0.01;
  return s;
}

const test::FrameArray* find(const std::vector<test::FrameArray>& arrays, const std::string& name) {
  for (const auto& a : arrays)
    if (a.name == name) return &a;
  return nullptr;
}

TEST(OutputFields, FramesCarryTheGroupAndTheChosenFields) {
  // Given the dam break with /output/fields = [mass, acceleration], when it runs, then
  // every frame holds the group of each particle (the fluid column is object 0, the tank
  // object 1; as many group-0 particles as fluid ones), the mass (the same for every
  // fluid particle: rho0 dp^2) and the acceleration as a 3-component vector.
  auto scene = coarse_dambreak();
  scene["output"]["fields"] = {"mass", "acceleration"};
  test::SceneFile file(scene);
  test::TempDir out;
  const auto r = run_flumen("run " + file.path + " --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto arrays = test::frame_arrays(test::read_text(out.file("frames/frame_000001.vtp")));
  const auto* group = find(arrays, "group");
  const auto* kind = find(arrays, "kind");
  const auto* mass = find(arrays, "mass");
  const auto* acceleration = find(arrays, "acceleration");
  ASSERT_TRUE(group && kind && mass && acceleration);
  const std::size_t n = kind->bytes.size();
  ASSERT_EQ(group->bytes.size(), 4 * n);
  ASSERT_EQ(mass->bytes.size(), 8 * n);
  EXPECT_EQ(acceleration->components, 3);
  EXPECT_EQ(acceleration->bytes.size(), 24 * n);
  std::size_t fluid = 0, in_column = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t g;
    double m;
    std::memcpy(&g, group->bytes.data() + 4 * i, 4);
    std::memcpy(&m, mass->bytes.data() + 8 * i, 8);
    const bool is_fluid = kind->bytes[i] == 0;
    fluid += is_fluid;
    in_column += g == 0;
    EXPECT_EQ(g, is_fluid ? 0u : 1u) << i;
    if (is_fluid) {
      EXPECT_NEAR(m, 1000 * 0.0146 * 0.0146, 1e-12) << i;
    }
  }
  EXPECT_EQ(fluid, 200u);
  EXPECT_EQ(in_column, fluid);
}

TEST(OutputFields, AllWritesEveryFieldOfTheScene) {
  // Given a scene with a shifting component, "fields": "all" writes its field too.
  auto scene = coarse_dambreak();
  scene["components"].push_back({{"type", "correction.shifting"}});
  scene["output"]["fields"] = "all";
  test::SceneFile file(scene);
  test::TempDir out;
  const auto r = run_flumen("run " + file.path + " --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto plan = run_flumen("plan " + file.path);
  const auto arrays = test::frame_arrays(test::read_text(out.file("frames/frame_000000.vtp")));
  for (const char* name : {"mass", "acceleration", "density_rate"}) {
    EXPECT_TRUE(find(arrays, name)) << name;
  }
  // Every field the plan lists is in the frame.
  std::size_t listed = 0;
  for (std::size_t at = plan.output.find("\nfields:\n"); at != std::string::npos;) {
    const std::size_t a = plan.output.find_first_not_of(' ', at + 1);
    if (a == std::string::npos || plan.output.compare(a, 6, "fields") == 0) {
      at = plan.output.find('\n', at + 1);
      continue;
    }
    const std::size_t b = plan.output.find(' ', a);
    if (b == std::string::npos) break;
    const std::string name = plan.output.substr(a, b - a);
    EXPECT_TRUE(find(arrays, name)) << name;
    ++listed;
    at = plan.output.find('\n', a);
  }
  EXPECT_GT(listed, 10u);
}

TEST(OutputFields, UnknownFieldIsAnErrorListingTheAvailableOnes) {
  auto scene = coarse_dambreak();
  scene["output"]["fields"] = {"mass", "vorticity"};
  test::SceneFile file(scene);
  const auto r = run_flumen("plan " + file.path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file.path + ":/output/fields/1: unknown field 'vorticity'; fields of "
                                      "this scene: mass, density_rate, acceleration"),
            std::string::npos)
      << r.output;
}

TEST(SetOverride, DashAppendsToAListAndCreatesAMissingOne) {
  // Given the dam break, --set 'probes.-={...}' adds a second front probe; on a scene
  // without probes the list is created; '-' on a non-list is an error naming the path.
  test::SceneFile file(coarse_dambreak());
  const auto r = run_flumen("plan " + file.path +
                            " --set 'probes.-={\"type\": \"probe.front\", \"name\": \"front2\"}'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("front:front "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("front:front2 "), std::string::npos) << r.output;
  auto bare = coarse_dambreak();
  bare.erase("probes");
  test::SceneFile bare_file(bare);
  const auto created = run_flumen("plan " + bare_file.path +
                                  " --set 'probes.-={\"type\": \"probe.front\", \"axis\": \"x\"}'");
  ASSERT_EQ(created.exit_code, 0) << created.output;
  EXPECT_NE(created.output.find("front:front "), std::string::npos) << created.output;
  const auto wrong = run_flumen("plan " + file.path + " --set 'fluid.-=3'");
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.output.find(file.path + ":/fluid: --set: '-' appends to a list"),
            std::string::npos)
      << wrong.output;
}

TEST(SetOverride, AxesAreNamedByLetter) {
  // probe.front's axis is "x", "y" or "z"; "z" in a 2D scene names the key.
  test::SceneFile file(coarse_dambreak());
  EXPECT_EQ(run_flumen("plan " + file.path + " --set probes.0.axis=y").exit_code, 0);
  const auto r = run_flumen("plan " + file.path + " --set probes.0.axis=z");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(":/probes/0/axis: \"z\" is not an axis of a 2D scene"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace flumen
