// Errors from plugin code: every kind of exception from every place a plugin is called
// gives one message naming the place, the documented exit code, never a signal; what a
// failed run wrote (frames, probe rows, summary.json) stays complete.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "test_support.hpp"

namespace flumen {
namespace {

using test::run_flumen;

// The coarse dam break with the throwing component added (at /components/4) and a frame
// every step.
struct ThrowingRun {
  test::TempDir dir;
  std::string scene, out;
  test::CommandResult result;
  ThrowingRun(const std::string& command, const std::string& where, const std::string& error) {
    auto s = test::dambreak_scene();
    s["discretisation"]["spacing"] = 0.0146;
    s["output"]["frame_interval"] = 1e-6;
    s["run"]["end_time"] = 0.05;
    s["components"].push_back({{"type", "test.throwing"}, {"where", where}, {"error", error}});
    scene = dir.file("scene.json");
    out = dir.file("out");
    test::write_text(scene, s.dump(2));
    result = run_flumen(command + " " + scene + " --out " + out + " --plugin-path " +
                        FLUMEN_TEST_THROWING_PLUGIN_DIR);
  }
};

// The one error message: exactly one line that starts with "flumen: error: ", the last.
std::string error_line(const std::string& output) {
  std::size_t count = 0, at = std::string::npos;
  for (std::size_t k = output.find("flumen: error: "); k != std::string::npos;
       k = output.find("flumen: error: ", k + 1)) {
    ++count;
    at = k;
  }
  if (count != 1) return std::to_string(count) + std::string(" error lines");
  const std::string line = output.substr(at);
  return line.back() == '\n' && std::count(line.begin(), line.end(), '\n') == 1
             ? line.substr(0, line.size() - 1)
             : "(the error line is not the last line)";
}

TEST(PluginErrors, ConstructionAndSetupErrorsNameTheJsonPath) {
  // Given an exception of each kind from a component's constructor or setup(), when the
  // scene is planned, then the message names the component's block (and the key an
  // InputError names), the exit code is 2 for input errors (3 for a SimulationError),
  // and no signal ends the process.
  for (const std::string where : {"constructor", "setup"})
    for (const std::string error : {"input", "simulation", "standard", "unknown"}) {
      SCOPED_TRACE(where + "/" + error);
      ThrowingRun r("plan", where, error);
      const std::string line = error_line(r.result.output);
      EXPECT_EQ(r.result.exit_code, error == "simulation" ? 3 : 2) << r.result.output;
      if (error == "input") {
        EXPECT_EQ(line, "flumen: error: " + r.scene + ":/components/4/error: thrown from " + where +
                            " (test.throwing)");
      } else {
        EXPECT_NE(line.find("/components/4"), std::string::npos) << line;
        EXPECT_NE(line.find("test.throwing"), std::string::npos) << line;
      }
      if (error == "standard") {
        EXPECT_NE(line.find("out of range: thrown from"), std::string::npos) << line;
      }
      if (error == "unknown") {
        EXPECT_NE(line.find("unknown type"), std::string::npos) << line;
      }
    }
}

// Every frame file is complete XML (ends with the closing tag).
void expect_frames_complete(const std::string& out) {
  std::size_t frames = 0;
  for (const auto& e : std::filesystem::directory_iterator(out + "/frames")) {
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(text.rfind("</VTKFile>"), std::string::npos) << e.path();
    ++frames;
  }
  EXPECT_GE(frames, 2u);
}

TEST(PluginErrors, RunErrorsNameStepTimeAndStageAndKeepWhatWasWritten) {
  // Given an exception of each kind from a stage (rates, observe), a time-step limit or
  // a summary figure, when the scene is run, then one message names the step, time and
  // stage (input errors also the JSON path), the exit code is 2 for an InputError and 3
  // otherwise, summary.json records the failure, and the frames and probe rows written
  // before it are complete.
  for (const std::string where : {"rates", "observe", "time_step_limit", "summary_figure"})
    for (const std::string error : {"input", "simulation", "standard", "unknown"}) {
      SCOPED_TRACE(where + "/" + error);
      ThrowingRun r("run", where, error);
      const std::string line = error_line(r.result.output);
      EXPECT_EQ(r.result.exit_code, error == "input" ? 2 : 3) << r.result.output;
      if (where == "summary_figure") {
        EXPECT_NE(line.find("summary figure 'throwing_figure' of test.throwing"), std::string::npos)
            << line;
      } else {
        EXPECT_NE(line.find("step 3 (t = "), std::string::npos) << line;
        EXPECT_NE(
            line.find(where == "time_step_limit"
                          ? "time-step limit test.throwing: throwing_limit"
                          : (where == "rates" ? "stage 'throwing_rates' of test.throwing"
                                              : "stage 'throwing_observer' of test.throwing")),
            std::string::npos)
            << line;
      }
      if (error == "input") {
        EXPECT_EQ(line.rfind("flumen: error: " + r.scene + ":/components/4/error: ", 0), 0u)
            << line;
      }
      const auto summary = test::read_json(r.out + "/summary.json");
      EXPECT_EQ(summary["status"].get<std::string>().rfind("failed: ", 0), 0u);
      expect_frames_complete(r.out);
      // The probe rows of the steps before the failure, each complete.
      std::ifstream probe(r.out + "/probes/throwing_" + where + ".csv");
      std::string row;
      std::vector<std::string> rows;
      while (std::getline(probe, row)) rows.push_back(row);
      ASSERT_GE(rows.size(), 3u);
      EXPECT_EQ(rows[0], "t,step");
      for (std::size_t k = 1; k < rows.size(); ++k)
        EXPECT_EQ(rows[k].find(','), rows[k].rfind(',')) << rows[k];
    }
}

TEST(PluginErrors, EquationOfStateConstructorErrorIsAMessageNotACrash) {
  // Given the Taylor-Green vortex (no gravity) without a sound speed or an expected
  // speed, when it is planned, then the EOS's own message names /eos/sound_speed.
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/taylor_green2d.json";
  const auto r =
      run_flumen("plan " + scene + " --set eos.sound_speed=0 --set fluid.expected_speed=0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(error_line(r.output).rfind("flumen: error: " + scene +
                                           ":/eos/sound_speed: cannot "
                                           "choose c0 automatically",
                                       0),
            0u)
      << r.output;
}

}  // namespace
}  // namespace flumen
