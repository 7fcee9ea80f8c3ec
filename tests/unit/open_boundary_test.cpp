// Open faces of the domain (issue 13): fluid that leaves through a face the scene
// declares open is removed and counted; through a closed face it stops the run with a
// message that names the face and does not blame the time step for a splash.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

namespace flumen {
namespace {

using test::run_flumen;

// The still tank (1 m wide, water 0.5 m deep, open-topped walls 0.7 m high, domain top at
// y = 1 m) with the water thrown up at 4.5 m/s: ballistically it would rise
// 4.5^2 / (2 g) = 1.03 m, so part of it crosses y = 1 m from t = 0.15 s.
const std::string kSplash = std::string(FLUMEN_SOURCE_DIR) + "/configs/still_water2d.json" +
                            " --set geometry.0.velocity=[0,4.5] --set run.end_time=0.3" +
                            " --set output.frame_interval=0.1 --log-level warn";

TEST(OpenBoundary, FluidLeavingThroughAnOpenTopIsRemovedAndCounted) {
  test::TempDir out;
  const auto r = run_flumen("run " + kSplash + " --set domain.open=[\\\"top\\\"] --out " +
                            out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = test::read_json(out.file("summary.json"));
  const long removed = s["outflow"]["total"].get<long>();
  EXPECT_GT(removed, 100) << s["outflow"];
  EXPECT_EQ(s["outflow"]["faces"]["y_max"].get<long>(), removed);
  // Mass is conserved once the removed mass is counted: rho0 dp^2 a particle.
  const double start = s["mass"]["start"], end = s["mass"]["end"];
  const double gone = s["outflow"]["mass"];
  EXPECT_NEAR(end + gone, start, 1e-12 * start);
  EXPECT_NEAR(gone, removed * 1000 * 0.02 * 0.02, 1e-9 * gone);
  EXPECT_EQ(s["particles"]["fluid"].get<long>(), 1250 - removed);
  // The probe's running count ends at the summary's total and never decreases.
  std::istringstream rows(test::read_text(out.file("probes/outflow.csv")));
  std::string line;
  std::getline(rows, line);
  EXPECT_EQ(line, "t,removed_y_max,removed_total");
  long last = 0;
  while (std::getline(rows, line)) {
    const long total = std::stol(line.substr(line.rfind(',') + 1));
    EXPECT_GE(total, last) << line;
    last = total;
  }
  EXPECT_EQ(last, removed);
}

TEST(OpenBoundary, LeavingThroughAClosedFaceNamesItAndDoesNotBlameTheTimeStep) {
  test::TempDir out;
  const auto r = run_flumen("run " + kSplash + " --out " + out.path().string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("left the domain through its closed y_max (top) face: position = "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("the flow carried it out, not an instability. Enlarge the domain, or "
                          "let fluid leave there: \"domain\": {\"open\": [\"y_max\"]}"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("time step may be too large"), std::string::npos) << r.output;
  EXPECT_EQ(
      test::read_json(out.file("summary.json"))["status"].get<std::string>().rfind("failed: ", 0),
      0u);
}

TEST(OpenBoundary, UnknownAndPeriodicFacesAreRefused) {
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/still_water2d.json";
  auto r = run_flumen("plan " + scene + " --set domain.open=[\\\"roof\\\"]");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(":/domain/open/0: 'roof' is not a face of a 2D domain; faces: x_min, "
                          "x_max, y_min, y_max, left, right, bottom, top"),
            std::string::npos)
      << r.output;
  r = run_flumen("plan " + std::string(FLUMEN_SOURCE_DIR) +
                 "/configs/benchmarks/periodic_box2d.json --set domain.open=[\\\"x_max\\\"]");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(":/domain/open/0: 'x_max' is on a periodic axis"), std::string::npos)
      << r.output;
}

// A run that removes particles, killed and resumed, ends as the run never stopped.
TEST(OpenBoundary, OutflowSurvivesACheckpointAndResume) {
  const std::string scene = kSplash + " --set domain.open=[\\\"top\\\"] --threads 2";
  test::TempDir full, cut;
  ASSERT_EQ(run_flumen("run " + scene + " --out " + full.path().string()).exit_code, 0);
  // Killed once its frame at t = 0.2 s exists: particles have been removed since t = 0.15 s,
  // and checkpoints were written every 0.02 s.
  const int killed = test::run_then_signal(
      "run " + scene + " --out " + cut.path().string() + " --checkpoint-interval 0.02",
      cut.file("frames/frame_000002.vtp"), 9, 0.0);
  ASSERT_EQ(killed, 128 + 9) << "the run ended before the kill";
  const auto r = run_flumen("resume " + cut.path().string() + " --log-level warn");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto a = test::read_json(full.file("summary.json"));
  const auto b = test::read_json(cut.file("summary.json"));
  EXPECT_EQ(b["state_hash"], a["state_hash"]);
  EXPECT_EQ(b["outflow"], a["outflow"]);
  EXPECT_EQ(test::read_text(cut.file("probes/outflow.csv")),
            test::read_text(full.file("probes/outflow.csv")));
}

}  // namespace
}  // namespace flumen
