// Bad input: one clear message naming the place, a non-zero exit, and nothing lost.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include "test_support.hpp"

namespace flumen {
namespace {

using test::run_flumen;

using BadScene = test::SceneFile;

void expect_error(const test::CommandResult& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << "expected '" << fragment << "' in:\n"
                                                        << r.output;
  // One message: a single line starting with "flumen: error:".
  EXPECT_EQ(r.output.rfind("flumen: error: ", 0), 0u) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(CliErrors, MalformedJsonNamesLineAndColumn) {
  test::TempDir dir;
  const auto path = dir.file("broken.json");
  test::write_text(path, "{\n  \"dimension\": 2,\n  \"fluid\": { \"density\": 1000,, }\n}\n");
  expect_error(run_flumen("plan " + path), path + ":3:30: malformed JSON");
}

TEST(CliErrors, OutputIsNotTheFolderOfARun) {
  // A user who types --output for --out is told, not left with results elsewhere.
  BadScene b(test::dambreak_scene());
  expect_error(run_flumen("run " + b.path + " --output elsewhere"),
               "--output (-o) names the file of 'manifest'; the folder of a run is --out DIR");
}

TEST(CliErrors, UnknownKeyNamesJsonPath) {
  auto s = test::dambreak_scene();
  s["fluid"]["densty"] = 1000;
  BadScene b(s);
  expect_error(run_flumen("plan " + b.path),
               b.path + ":/fluid/densty: unknown key; allowed keys: density, gravity");
}

TEST(CliErrors, WrongTypeNamesJsonPathAndExpectedType) {
  BadScene b(test::dambreak_scene());
  expect_error(run_flumen("plan " + b.path + " --set discretisation.spacing=abc"),
               b.path + ":/discretisation/spacing: \"abc\" is a string, expected a number");
}

TEST(CliErrors, OutOfRangeNamesPathRangeAndComponent) {
  auto s = test::dambreak_scene();
  s["components"][2]["alpha"] = 3.0;
  BadScene b(s);
  expect_error(run_flumen("run " + b.path),
               b.path + ":/components/2/alpha: 3.0 is outside [0, 1] (viscosity.artificial)");
}

TEST(CliErrors, UnknownComponentListsKnownOnesAndSuggests) {
  auto s = test::dambreak_scene();
  s["kernel"]["type"] = "kernel.cubic_splin";
  BadScene b(s);
  const auto r = run_flumen("plan " + b.path);
  expect_error(
      r,
      b.path + ":/kernel/type: unknown component 'kernel.cubic_splin'; known kernel components: ");
  EXPECT_NE(r.output.find("kernel.wendland_c2"), std::string::npos);
  EXPECT_NE(r.output.find("did you mean 'kernel.cubic_spline'?"), std::string::npos);
}

TEST(CliErrors, MissingPluginLibraryNamesTheFile) {
  auto s = test::dambreak_scene();
  s["kernel"]["type"] = "kernel.missing_library";
  BadScene b(s);
  expect_error(run_flumen("plan " + b.path + " --plugin-path " FLUMEN_TEST_PLUGIN_DIR),
               "libflumen_test_not_built.so: plugin library not found");
}

TEST(CliErrors, AbiMismatchIsRefusedBeforeRegistration) {
  auto s = test::dambreak_scene();
  s["kernel"]["type"] = "kernel.wrong_abi";
  BadScene b(s);
  const auto r = run_flumen("plan " + b.path + " --plugin-path " FLUMEN_TEST_PLUGIN_DIR);
  expect_error(r, "libflumen_test_wrong_abi.so: plugin ABI 999 does not match the core's ABI");
  EXPECT_NE(r.output.find(":/kernel/type: "), std::string::npos) << r.output;
}

TEST(CliErrors, MissingSceneFile) {
  expect_error(run_flumen("run /nonexistent/scene.json"),
               "/nonexistent/scene.json: cannot open scene file");
}

// Issue 13: a spacing that would make 4e12 particles is refused before any is made (it
// ran for ever), with the estimate; --max-particles sets the limit. The dam break makes
// 4 658 particles; its geometry's estimate (bounding boxes) is 5 160, within 11 %.
TEST(CliErrors, TooManyParticlesAreRefusedBeforeAnyIsMade) {
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/dambreak2d.json";
  expect_error(run_flumen("plan " + scene + " --set discretisation.spacing=1e-7"),
               "/discretisation/spacing: the geometry makes about 4.26e+12 particles");
  expect_error(run_flumen("run " + scene + " --max-particles 5000"),
               "about 5.16e+03 particles (0.00516 GB at 1e+03 B each), more than --max-particles");
  EXPECT_EQ(run_flumen("plan " + scene + " --max-particles 5200").exit_code, 0);
  expect_error(run_flumen("plan " + scene + " --max-particles -1"),
               "--max-particles: must be >= 0");
}

// The files of a folder, relative to it, sorted.
std::vector<std::string> files_in(const test::TempDir& dir) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir.path()))
    files.push_back(std::filesystem::relative(e.path(), dir.path()).string());
  std::sort(files.begin(), files.end());
  return files;
}

// Issue 13: a second run into the folder of a longer one left the old frames beside the
// new particles.pvd. Now it is refused, the earlier files untouched; with --overwrite
// the earlier run's files (and only they) are replaced, frames included.
TEST(CliErrors, AFolderWithAnEarlierRunIsRefusedUnlessOverwriteIsGiven) {
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/dambreak2d.json";
  test::TempDir out;
  const std::string run = "run " + scene + " --out " + out.path().string() +
                          " --set output.frame_interval=0.002 --log-level warn";
  ASSERT_EQ(run_flumen(run + " --set run.end_time=0.01").exit_code, 0);
  test::write_text(out.file("notes.txt"), "the user's own file\n");
  const auto before = files_in(out);
  const std::string summary = test::read_text(out.file("summary.json"));
  expect_error(run_flumen(run + " --set run.end_time=0.004"),
               out.path().string() +
                   ": holds the results of an earlier run (2 run files, 6 frames, 1 probe files); "
                   "give --overwrite to replace them, or another --out");
  EXPECT_EQ(files_in(out), before);
  EXPECT_EQ(test::read_text(out.file("summary.json")), summary);

  ASSERT_EQ(run_flumen(run + " --set run.end_time=0.004 --overwrite").exit_code, 0);
  EXPECT_EQ(files_in(out), (std::vector<std::string>{
                               "frames", "frames/frame_000000.vtp", "frames/frame_000001.vtp",
                               "frames/frame_000002.vtp", "notes.txt", "particles.pvd", "probes",
                               "probes/front.csv", "summary.json"}));
  EXPECT_EQ(test::read_text(out.file("notes.txt")), "the user's own file\n");
  const std::string pvd = test::read_text(out.file("particles.pvd"));
  EXPECT_EQ(std::count(pvd.begin(), pvd.end(), '\n'), 3 + 3 + 2) << pvd;
}

// A second process writing into the folder of a run still alive (a resume started while
// the run goes on truncated its probe files): the folder is locked for the run's length,
// and a run or resume into it is refused before it touches a file.
TEST(CliErrors, AFolderARunIsWritingIntoIsRefused) {
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/dambreak2d.json";
  test::TempDir out;
  const std::string run = "run " + scene + " --out " + out.path().string() +
                          " --set output.frame_interval=0.002 --set run.end_time=0.004 "
                          "--log-level warn --checkpoint-interval 0.002";
  ASSERT_EQ(run_flumen(run).exit_code, 0);
  std::filesystem::remove(out.file("summary.json"));  // a run still alive has none yet
  const auto before = files_in(out);
  const std::string probe = test::read_text(out.file("probes/front.csv"));
  // The lock a running flumen holds, taken here.
  const int fd = ::open(out.path().c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string busy = out.path().string() +
                           ": another flumen process is writing into this folder; wait for it "
                           "to end or stop it (SIGINT writes a checkpoint), or give another --out";
  expect_error(run_flumen("resume " + out.path().string()), busy);
  expect_error(run_flumen(run + " --overwrite"), busy);
  EXPECT_EQ(files_in(out), before);
  EXPECT_EQ(test::read_text(out.file("probes/front.csv")), probe);
  ::close(fd);  // the run ended: the folder is free again
  EXPECT_EQ(run_flumen(run + " --overwrite").exit_code, 0);
}

TEST(CliErrors, WrongKindOfComponentInASection) {
  auto s = test::dambreak_scene();
  s["kernel"]["type"] = "eos.tait";
  BadScene b(s);
  expect_error(run_flumen("plan " + b.path),
               ":/kernel/type: 'eos.tait' is a eos component, expected a kernel");
}

TEST(CliErrors, RejectedSceneLeavesEarlierResultsIntact) {
  // Given an output folder holding an earlier run's results,
  test::TempDir out;
  std::filesystem::create_directories(out.path() / "frames");
  test::write_text(out.file("summary.json"), "{\"earlier\": true}\n");
  test::write_text(out.file("frames/frame_000000.vtp"), "earlier frame\n");
  auto s = test::dambreak_scene();
  s["discretisation"]["smoothing_ratio"] = -1;
  BadScene b(s);
  // When a scene that fails validation is run into it,
  expect_error(run_flumen("run " + b.path + " --out " + out.path().string()),
               ":/discretisation/smoothing_ratio: -1 is outside [0.5, 4]");
  // Then the folder holds exactly what it held before.
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(out.path()))
    files.push_back(std::filesystem::relative(e.path(), out.path()).string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"frames", "frames/frame_000000.vtp", "summary.json"}));
  std::ifstream in(out.file("summary.json"));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "{\"earlier\": true}\n");
}

// The non-finite state / too large time step case is in the stability suite
// (Stability.TooLargeFixedTimeStepStopsWithTheGuardsMessage), which also decodes the frames.

// The sediment phase (issue 16): a sediment object needs the component that moves it, the
// component needs a sediment object heavier than water, and the fluid's forms must be
// those that take a neighbour by its volume.
TEST(CliErrors, SedimentWithoutItsPrerequisitesIsRefused) {
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/sediment_bed2d.json";
  expect_error(run_flumen("plan " + scene + " --set components.1.enabled=false"),
               scene +
                   ":/geometry/0/phase: 'bed' is a sediment, which needs a component of kind "
                   "sediment to move it");
  expect_error(run_flumen("plan " + scene + " --set geometry.0.phase=water"),
               scene + ":/components/1: no geometry object has \"phase\": \"sediment\"");
  expect_error(run_flumen("plan " + scene + " --set geometry.0.density=0"),
               scene + ":/components/1: the sediment objects have the water's density");
  expect_error(run_flumen("plan " + scene + " --set components.0.momentum_form=density_squared"),
               scene + ":/components/0: the scene has fluids of several rest densities");
  expect_error(run_flumen("plan " + scene + " --set geometry.0.phase=sand"),
               scene + ":/geometry/0/phase");
  expect_error(run_flumen("plan " + scene + " --set components.1.friction_angle=75"),
               scene + ":/components/1/friction_angle");
  // Coulomb bed friction (the default) with phi = 0 would hold nothing.
  expect_error(run_flumen("plan " + scene + " --set components.1.friction_angle=0"),
               scene +
                   ":/components/1: \"bed_friction\": \"coulomb\" (the default) needs a "
                   "friction angle above 0");
  // The held rigid regime acts only on particles freed by the slide test (c0 raised: the
  // scene's 10 m/s draws eos.tait's warning, a line before the error).
  const std::string column = std::string(FLUMEN_SOURCE_DIR) + "/configs/column_collapse2d.json";
  expect_error(
      run_flumen("plan " + column + " --set components.1.release=erosion --set eos.sound_speed=20"),
      column +
          ":/components/1: \"rigid_regime\": \"held\" acts on particles freed by "
          "the slide test");
}

}  // namespace
}  // namespace flumen

namespace flumen {
namespace {

TEST(CliErrors, DuplicateComponentNameReportsBothLibraries) {
  const auto r = test::run_flumen("plugins --plugin-path " FLUMEN_TEST_DUPLICATE_PLUGIN_DIR);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("component 'kernel.cubic_spline' is provided twice: by "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("libflumen_test_duplicate.so"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("libflumen_kernels.so"), std::string::npos) << r.output;
}

TEST(CliErrors, RetiredWallKeysNameTheirReplacement) {
  // Given the dam break with the wave-1 per-component wall flags, each is refused with the
  // boundary component's decision named.
  auto s = test::dambreak_scene();
  s["components"][0]["walls"] = "exclude";
  BadScene a(s);
  expect_error(run_flumen("plan " + a.path),
               a.path +
                   ":/components/0/walls: 'walls' is no longer a key of fluid.continuity: "
                   "the boundary component now decides whether wall particles enter the sum");
  auto v = test::dambreak_scene();
  v["components"][2]["walls"] = "free_slip";
  BadScene b(v);
  expect_error(run_flumen("plan " + b.path),
               b.path +
                   ":/components/2/walls: 'walls' is no longer a key of viscosity.artificial: "
                   "the boundary component's \"viscosity\" (no_slip or free_slip)");
  auto g = test::dambreak_scene();
  g["components"][3] = {{"type", "boundary.ghost"}, {"velocity", "no_slip"}};
  BadScene c(g);
  expect_error(run_flumen("plan " + c.path),
               c.path +
                   ":/components/3/velocity: 'velocity' is no longer a key of boundary.ghost: "
                   "renamed to \"viscosity\"");
}

TEST(CliErrors, OneWallDecisionPerSceneFromItsBoundaryComponent) {
  // Given the dam break with each wall method, the plan states the one decision: wall
  // particles in the fluid's sums for particle walls only, viscosity with the wall
  // particles as the boundary's "viscosity" says (surface methods: never); and two wall
  // methods in one scene are refused.
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"boundary.dummy", "enter", "no-slip"},
      {"boundary.dynamic", "enter", "no-slip"},
      {"boundary.repulsive", "stay out of", "no-slip"},
      {"boundary.ghost", "stay out of", "free-slip"},
  };
  for (const auto& [method, sums, viscosity] : cases) {
    auto s = test::dambreak_scene();
    s["components"][3] = {{"type", method}};
    BadScene b(s);
    const auto r = run_flumen("plan " + b.path);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("walls (" + method + "): wall particles " + sums +
                            " the fluid's sums; viscosity " + viscosity + " with them"),
              std::string::npos)
        << r.output;
  }
  auto s = test::dambreak_scene();
  s["components"][3]["viscosity"] = "free_slip";
  BadScene f(s);
  EXPECT_NE(run_flumen("plan " + f.path).output.find("viscosity free-slip with them"),
            std::string::npos);
  s["components"].push_back({{"type", "boundary.repulsive"}});
  BadScene two(s);
  const auto r = run_flumen("plan " + two.path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("name one"), std::string::npos) << r.output;
}

TEST(CliErrors, ValuesNamedAfterTheSeedNameTheirNewName) {
  auto s = test::dambreak_scene();
  s["components"][0]["form"] = "seed";
  BadScene a(s);
  expect_error(run_flumen("plan " + a.path),
               a.path +
                   ":/components/0/form: 'seed' is no longer a value of form "
                   "(fluid.continuity): renamed \"mass\"");
  auto m = test::dambreak_scene();
  m["components"][1]["form"] = "symmetric";
  BadScene b(m);
  expect_error(run_flumen("plan " + b.path),
               b.path +
                   ":/components/1/form: 'symmetric' is no longer a value of form "
                   "(fluid.momentum): renamed \"density_product\"");
}

TEST(CliErrors, AnAngularVelocityIsANumberIn2D) {
  // The flap turns at -0.2 rad/s about z; the 3-vector of wave 1 names the 2D form.
  const std::string flap = std::string(FLUMEN_SOURCE_DIR) + "/configs/flap2d.json";
  EXPECT_EQ(run_flumen("plan " + flap).exit_code, 0);
  expect_error(run_flumen("plan " + flap + " --set 'components.5.angular_velocity=[0,0,-0.2]'"),
               flap +
                   ":/components/5/angular_velocity: [0,0,-0.2]: in 2D this is one number "
                   "(about z)");
}

TEST(CliErrors, APressureSensorOutsideTheDomainIsRefused) {
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/dambreak2d_buchner.json";
  expect_error(run_flumen("plan " + scene + " --set 'probes.0.position=[9, 0.16]'"),
               scene +
                   ":/probes/0/position: (9, 0.16) lies outside the domain: the sensor would "
                   "read 0 for the whole run (probe.pressure)");
}

TEST(CliErrors, APressureSensorInsideAWallObjectIsRefused) {
  // The Buchner tank's P1 sensor sits on the right wall's face (x = 3.22 m); moved 2 cm
  // into the wall, behind the face, it is refused naming the object. On the face it runs.
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/dambreak2d_buchner.json";
  expect_error(run_flumen("plan " + scene + " --set 'probes.0.position=[3.24, 0.16]'"),
               scene +
                   ":/probes/0/position: (3.24, 0.16) lies inside the wall object 'tank' (behind "
                   "its surface): put the sensor on the wall's face or in the fluid "
                   "(probe.pressure)");
}

TEST(CliErrors, MotionsOfOneObjectAndSampledMotionsWithoutTheirFileAreRefused) {
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/piston2d.json";
  auto s = test::shipped_scene("piston2d.json");
  auto second = s["components"][5];
  second["name"] = "again";
  s["components"].push_back(second);
  BadScene twice(s);
  expect_error(run_flumen("plan " + twice.path),
               ":/components/6: object 'piston' is moved by both motion.prescribed (motion:piston) "
               "and motion.prescribed[again] (motion:piston); one component moves an object");
  expect_error(run_flumen("plan " + scene + " --set components.5.translation=time_series"),
               scene + ":/components/5/file: a time_series motion needs the file of its samples");
  expect_error(
      run_flumen("plan " + scene +
                 " --set components.5.translation=time_series --set components.5.file=nowhere.csv"),
      scene + ":/components/5/file: cannot open the time series '" +
          std::string(FLUMEN_SOURCE_DIR) + "/configs/nowhere.csv'");
}

// The wave flume's components name the key and what is wrong with it.
TEST(CliErrors, WaveFlumeInputIsCheckedAtItsPlace) {
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/waveflume2d.json";
  const std::string at = scene + ":";
  expect_error(
      run_flumen("plan " + scene + " --set probes.0.x=30"),
      at + "/probes/0/x: the gauge at x = 30 m lies outside the domain (probe.wave_gauge)");
  expect_error(run_flumen("plan " + scene + " --set probes.6.x=23.9 --set geometry.0.max.0=20"),
               at + "/probes/6/x: no water stands at the gauge at t = 0 (x = 23.9 m)");
  expect_error(run_flumen("plan " + scene + " --set probes.0.measure=height"),
               at + "/probes/0/measure: the wave analysis (period, window, reference_height) is "
                    "for \"measure\": \"elevation\"");
  expect_error(run_flumen("plan " + scene + " --set probes.3.measure=height --set probes.3.bed=-9"),
               at + "/probes/3/bed: the bed at z = -9 m lies outside the domain");
  expect_error(run_flumen("plan " + scene + " --set probes.0.measure=depth"),
               at + "/probes/0/measure:");
  expect_error(run_flumen("plan " + scene + " --set probes.0.y=0.2"),
               at + "/probes/0/y: a 2D gauge stands on the vertical through x");
  expect_error(run_flumen("plan " + scene + " --set 'probes.0.window=[3, 2]'"),
               at + "/probes/0/window: the gauge's wave analysis needs a \"period\" > 0");
  expect_error(run_flumen("plan " + scene + " --set components.5.object=flume"),
               at + "/components/5/depth: no water stands in front of the paddle 'flume'");
  expect_error(run_flumen("plan " + scene + " --set components.5.order=3"),
               at + "/components/5/order: 3 is outside [1, 2] (wavemaker.piston)");
  expect_error(run_flumen("plan " + scene + " --set components.5.period=0"),
               at + "/components/5/period:");
  expect_error(run_flumen("plan " + scene +
                          " --set components.5.type=wavemaker.flap --set components.5.hinge=0.6"),
               at + "/components/5/hinge: the hinge (0.6 m above the bed) must lie below the "
                    "still-water level (depth 0.5 m) (wavemaker.flap)");
  // A raised hinge: the flap object must not reach below it (that part would turn back).
  expect_error(
      run_flumen("plan " + std::string(FLUMEN_SOURCE_DIR) +
                 "/configs/waveflume2d_flap.json --set components.5.hinge=0.1"),
      "/components/5/hinge: the flap 'paddle' reaches down to z = 0.0125 m, below its hinge at "
      "z = 0.1 m");
  expect_error(run_flumen("plan " + scene + " --set components.6.x_end=19"),
               at + "/components/6/x_end: the zone has no length");
  expect_error(
      run_flumen("plan " + scene + " --set components.6.x_start=40 --set components.6.x_end=45"),
      at + "/components/6/x_start: the zone [40, 45] m lies outside the domain");
  // Both wavemakers move the paddle: one object, one writer.
  expect_error(run_flumen("plan " + scene +
                          " --set 'components.6={\"type\": \"wavemaker.flap\", \"object\": "
                          "\"paddle\", \"wave_height\": 0.05, \"period\": 2}'"),
               at + "/components/6: object 'paddle' is moved by both wavemaker.piston");
}

}  // namespace
}  // namespace flumen
namespace flumen {
namespace {

// Rigid bodies (issue 15): what the coupling cannot do is refused with its place.
TEST(CliErrors, RigidBodyWithoutItsPrerequisitesIsRefused) {
  const std::string scene = std::string(FLUMEN_SOURCE_DIR) + "/configs/floating_box2d.json";
  // The separate fluid components do not give the body its load (fluid.wcsph does).
  auto separate = test::shipped_scene("floating_box2d.json");
  separate["components"][0] = {{"type", "fluid.momentum"}};
  separate["components"].push_back({{"type", "fluid.continuity"}});
  const BadScene bad(separate);
  expect_error(run_flumen("plan " + bad.path),
               bad.path +
                   ":/components/0: the scene has rigid bodies, whose fluid force this component "
                   "does not yet give; use fluid.wcsph");
  expect_error(run_flumen("plan " + scene + " --set components.2.mass=5"),
               scene + ":/components/2/mass: give the body's density or its mass, not both");
  expect_error(run_flumen("plan " + scene + " --set components.2.object=water"),
               scene + ":/components/2/object: 'water' holds fluid particles");
  expect_error(run_flumen("plan " + scene + " --set geometry.2.displaces_fluid=false"),
               "overlaps wall 'box' (/geometry/2)");
}

}  // namespace
}  // namespace flumen
