// A study keeps what it has only while it is still the study's (issue 13): points keyed
// by their resolved scene, every scene and metric checked before the first run, and a
// stopped study continued where it stopped.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace flumen {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// The interpolation scene (one step a run): estimator x disorder, 4 runs.
json tiny_study(const json& set = json::object()) {
  return json{
      {"name", "tiny"},
      {"scene", std::string(FLUMEN_SOURCE_DIR) + "/configs/interpolation2d.json"},
      {"set", set},
      {"grid",
       {{{"name", "estimator"}, {"path", "probes.0.estimator"}, {"values", {"plain", "corrected"}}},
        {{"name", "disorder"}, {"path", "geometry.0.jitter"}, {"values", {0.0, 0.2}}}}},
      {"metric",
       {{"type", "summary"},
        {"name", "gradient_l2_edge"},
        {"pointer", "/component_figures/probe.interpolation/gradient_l2_edge"}}},
      {"output", "out"}};
}

// A study whose variant changed reruns the points of that variant, and says so; it used
// to report "0 runs to do" and recompute the metric from the old runs.
TEST(StudyReliability, PointsWhoseSceneChangedRunAgain) {
  test::TempDir dir;
  const std::string study = dir.file("study.json");
  auto s = tiny_study();
  const auto disorder = [](double some) {
    return json{{"name", "disorder"},
                {"variants",
                 {{{"label", "none"}, {"set", {{"geometry.0.jitter", 0.0}}}},
                  {{"label", "some"}, {"set", {{"geometry.0.jitter", some}}}}}}};
  };
  s["grid"][1] = disorder(0.2);
  test::write_text(study, s.dump());
  ASSERT_EQ(test::run_flumen("study " + study + " --no-plots").exit_code, 0);
  s["grid"][1] = disorder(0.3);
  test::write_text(study, s.dump());
  const auto r = test::run_flumen("study " + study + " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 run(s) of points whose scene changed since they ran, run again: "
                          "p001_plain_some/rep0, p003_corrected_some/rep0"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("2 runs to do (2 finished before, 0 to resume)"), std::string::npos)
      << r.output;
}

// A mistyped grid path: refused before any run, with the scene's own message in full
// (it used to start all runs and show only "cannot use value() with null").
TEST(StudyReliability, AMistypedGridPathIsRefusedBeforeAnyRun) {
  test::TempDir dir;
  auto s = tiny_study();
  s["grid"][0]["path"] = "probes.0.estimater";
  const std::string study = dir.file("study.json");
  test::write_text(study, s.dump());
  const auto r = test::run_flumen("study " + study + " --no-plots");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("study.json: /grid: point p000_plain_0: "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("configs/interpolation2d.json:/probes/0/estimater: unknown key"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir.file("out/runs/p000_plain_0")));
}

// A metric that names a probe column or a summary figure the scene does not write.
TEST(StudyReliability, AMetricTheScenesDoNotWriteIsRefusedBeforeAnyRun) {
  test::TempDir dir;
  const std::string study = dir.file("study.json");
  auto s = tiny_study();
  s["metric"]["pointer"] = "/component_figures/probe.interpolation/gradient_l2_egde";
  test::write_text(study, s.dump());
  auto r = test::run_flumen("study " + study + " --no-plots");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("metric 'gradient_l2_edge': the scene gives no summary figure "
                          "/component_figures/probe.interpolation/gradient_l2_egde (its figures: "),
            std::string::npos)
      << r.output;
  test::write_text(dir.file("reference.csv"), "t,x\n0.001,0.1\n");
  s = tiny_study();
  s["scene"] = std::string(FLUMEN_SOURCE_DIR) + "/configs/dambreak2d.json";
  s["grid"] = {{{"name", "cfl"}, {"path", "integrator.cfl"}, {"values", {0.2}}}};
  s["metric"] = {{"type", "probe_reference"},
                 {"name", "front"},
                 {"probe", "front"},
                 {"column", "x_frnt"},
                 {"reference", "reference.csv"}};
  test::write_text(study, s.dump());
  r = test::run_flumen("study " + study + " --no-plots");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("metric 'front': probe 'front' has no column 'x_frnt' (its columns: "
                          "x_front)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir.file("out/runs")) && !fs::is_empty(dir.file("out/runs")));
}

// A plotting failure shows its cause (the script's last lines), not only that it failed.
TEST(StudyReliability, APlottingFailureShowsItsCause) {
  test::TempDir dir;
  const std::string study = dir.file("study.json");
  test::write_text(study, tiny_study().dump());
  test::write_text(dir.file("plot.py"),
                   "print('reading study.csv')\n"
                   "raise RuntimeError('the real cause')\n");
  ASSERT_EQ(test::run_flumen("study " + study + " --no-plots").exit_code, 0);
  const std::string cmd = std::string("FLUMEN_PLOT_SCRIPT=") + dir.file("plot.py") +
                          " FLUMEN_PLUGIN_PATH= " + FLUMEN_BINARY + " study " + study + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, n);
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 2) << output;
  EXPECT_NE(output.find("flumen: error: plotting failed: "), std::string::npos) << output;
  EXPECT_NE(output.find("RuntimeError: the real cause"), std::string::npos) << output;
  EXPECT_NE(output.find("study.csv and study.md are written"), std::string::npos) << output;
}

// SIGINT to a study stops its runs, each with a checkpoint (exit 130); the next call
// resumes them, and each ends as the same run never stopped.
TEST(StudyReliability, AStoppedStudyResumesItsRuns) {
  test::TempDir dir;
  const std::string study = dir.file("study.json");
  const std::string piston = std::string(FLUMEN_SOURCE_DIR) + "/configs/piston2d.json";
  test::write_text(
      study, json{{"name", "pistons"},
                  {"scene", piston},
                  {"set", {{"run.end_time", 0.1}}},
                  {"grid", {{{"name", "cfl"}, {"path", "integrator.cfl"}, {"values", {0.2}}}}},
                  {"metric", {{"type", "summary"}, {"name", "steps"}, {"pointer", "/steps"}}},
                  {"output", "out"}}
                 .dump());
  const std::string frame = dir.file("out/runs/p000_0.2/rep0/frames/frame_000001.vtp");
  ASSERT_EQ(test::run_then_signal("study " + study + " --no-plots", frame, SIGINT, 0.0), 130);
  const auto stopped = test::read_json(dir.file("out/runs/p000_0.2/rep0/summary.json"));
  ASSERT_EQ(stopped["status"], "interrupted");
  const auto r = test::run_flumen("study " + study + " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 runs to do (0 finished before, 1 to resume)"), std::string::npos)
      << r.output;
  const auto resumed = test::read_json(dir.file("out/runs/p000_0.2/rep0/summary.json"));
  EXPECT_EQ(resumed["status"], "completed");
  EXPECT_TRUE(resumed["resumed"].get<bool>());
  test::TempDir direct;
  ASSERT_EQ(test::run_flumen("run " + piston + " --out " + direct.path().string() +
                             " --set run.end_time=0.1 --set integrator.cfl=0.2 --threads 1 "
                             "--log-level warn")
                .exit_code,
            0);
  EXPECT_EQ(resumed["state_hash"], test::read_json(direct.file("summary.json"))["state_hash"]);
}

}  // namespace
}  // namespace flumen
