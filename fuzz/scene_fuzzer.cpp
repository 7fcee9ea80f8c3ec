// Fuzz target: a scene file's text through the loader and the whole validation of
// `flumen plan` (schemas, geometry, plugins, the plan). Bad input must end in an
// InputError (one clear message); any other exception, a crash, a hang or a leak is a
// bug. At most 5 000 particles (the particle guard), so that one input stays fast.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "flumen/error.hpp"
#include "flumen/plugin_catalog.hpp"
#include "flumen/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flumen;
  // One catalog for the whole session: it keeps the plugin libraries loaded.
  static const PluginCatalog catalog(plugin_search_path({}));
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Scene scene = parse_scene(text, "/nonexistent/fuzz/scene.json");
    const auto sim = Simulation::create(scene, catalog, {.max_particles = 5000});
    (void)sim->plan();
  } catch (const InputError&) {
    // the expected answer to bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
