// The inputs that once failed a fuzz target (tools/fuzz.sh), and its seeds, through the
// same code as the fuzzers: each must end in success or a flumen::InputError, never in
// another exception (a crash fails the test program itself).
#include <gtest/gtest.h>

#include <filesystem>

#include "flumen/error.hpp"
#include "flumen/plugin_catalog.hpp"
#include "flumen/simulation.hpp"
#include "stl_mesh.hpp"
#include "test_support.hpp"

namespace flumen {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(FLUMEN_TEST_DATA_DIR) / "fuzz" / target))
    files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(FuzzRegressions, SceneInputsEndInSuccessOrAnInputError) {
  const PluginCatalog catalog(plugin_search_path({}));
  for (const auto& file : inputs("scene")) {
    SCOPED_TRACE(file.string());
    try {
      const Scene scene =
          parse_scene(test::read_text(file.string()), "/nonexistent/fuzz/scene.json");
      (void)Simulation::create(scene, catalog, {.max_particles = 5000})->plan();
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
}

TEST(FuzzRegressions, StlInputsEndInSuccessOrAnInputError) {
  const auto files = inputs("stl");
  ASSERT_GE(files.size(), 3u);  // the seeds at least
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    try {
      const auto mesh = parse_stl(test::read_text(file.string()), file.string());
      (void)open_edge_count(mesh);
      (void)inside_mesh(mesh, Eigen::Vector3d(0.1, 0.2, 0.3));
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
}

}  // namespace
}  // namespace flumen
