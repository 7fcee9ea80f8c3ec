// Several instances of one component in a scene, each with a "name": their stages,
// fields and summary figures are kept apart; without names a second one is refused.
#include <gtest/gtest.h>

#include <regex>

#include "test_support.hpp"

namespace flumen {
namespace {

using test::run_flumen;

// The piston channel with a second motion (of the tank): components/5 moves the piston,
// components/6 the tank.
nlohmann::json two_motions() {
  auto s = test::shipped_scene("piston2d.json");
  auto second = s["components"][5];
  second["object"] = "tank";
  s["components"].push_back(second);
  return s;
}

TEST(Instances, ASecondUnnamedInstanceIsRefusedNamingTheFirst) {
  test::SceneFile file(two_motions());
  const auto r = run_flumen("plan " + file.path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file.path + ":/components/6/type: 'motion.prescribed' is already "
                                      "named at /components/5; give each instance its own "
                                      "\"name\""),
            std::string::npos)
      << r.output;
}

TEST(Instances, NamedInstancesHaveTheirOwnStagesAndFields) {
  // Given two named motions (of two objects) and two named artificial viscosities, the
  // plan lists a stage for each motion, writing its object's state, and a field for
  // each viscosity, labelled with the instance.
  auto s = two_motions();
  s["components"][5]["name"] = "paddle";
  s["components"][6]["name"] = "tank";
  auto second = s["components"][2];
  ASSERT_EQ(second["type"], "viscosity.artificial");
  s["components"][2]["name"] = "bulk";
  second["name"] = "extra";
  s["components"].push_back(second);
  test::SceneFile file(s);
  const auto r = run_flumen("plan " + file.path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* pattern :
       {R"(motion:piston\s+motion\.prescribed\[paddle\]\s+reads: -; writes: objects@piston\n)",
        R"(motion:tank\s+motion\.prescribed\[tank\]\s+reads: -; writes: objects@tank\n)",
        R"(viscous_rate\.bulk\s+\(viscosity\.artificial\[bulk\]\))",
        R"(viscous_rate\.extra\s+\(viscosity\.artificial\[extra\]\))"})
    EXPECT_TRUE(std::regex_search(r.output, std::regex(pattern))) << pattern << "\n" << r.output;
  // Two instances with one name are refused at the second one's name.
  s["components"][6]["name"] = "paddle";
  test::SceneFile same(s);
  const auto dup = run_flumen("plan " + same.path);
  EXPECT_EQ(dup.exit_code, 2);
  EXPECT_NE(dup.output.find(same.path + ":/components/6/name: 'motion.prescribed[paddle]' is "
                                        "already named at /components/5"),
            std::string::npos)
      << dup.output;
}

TEST(Instances, SummaryFiguresArePerInstance) {
  // Given the still-water tank with two hydrostatic probes, summary.json holds the
  // figures of each under its own label, and both measure the same state.
  auto s = test::shipped_scene("still_water2d.json");
  s["run"]["end_time"] = 0.01;
  for (const char* name : {"first", "second"})
    s["probes"].push_back({{"type", "probe.hydrostatic"}, {"name", name}, {"surface", 0.5}});
  test::SceneFile file(s);
  test::TempDir out;
  const auto r = run_flumen("run " + file.path + " --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = test::read_json(out.file("summary.json"))["component_figures"];
  ASSERT_TRUE(j.contains("probe.hydrostatic[first]")) << j.dump();
  ASSERT_TRUE(j.contains("probe.hydrostatic[second]")) << j.dump();
  EXPECT_EQ(j["probe.hydrostatic[first]"]["pressure_l2"],
            j["probe.hydrostatic[second]"]["pressure_l2"]);
}

TEST(Instances, TwoProbesWithOneFileNameAreOneMessageWithTheFileOnce) {
  auto s = test::dambreak_scene();
  s["probes"].push_back(s["probes"][0]);
  test::SceneFile file(s);
  const auto r = run_flumen("plan " + file.path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output, "flumen: error: " + file.path +
                          ":/probes/1/name: two probes write probes/front.csv; give each its "
                          "own \"name\" (probe.front)\n");
}

}  // namespace
}  // namespace flumen
