// The flumen command: run, plan, plugins, describe, bench and manifest.
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "flumen/error.hpp"
#include "flumen/plugin_catalog.hpp"
#include "flumen/simulation.hpp"
#include "flumen/version.hpp"

namespace po = boost::program_options;
using namespace flumen;

namespace {

const char* kUsage = R"(usage: flumen COMMAND [ARGS] [OPTIONS]

commands:
  run SCENE        run a scene (--out DIR, --threads N, --set path=value, --log-level L)
  plan SCENE       validate a scene; print the libraries it loads and its ordered stages
  plugins          list the components found in plugin manifests (loads no code)
  describe NAME    print a component's parameters
  bench SCENE      time a number of steps without output (--steps N, --threads N)
  manifest LIB     write the manifest of a plugin library (-o FILE); used by the build

common options:
  --plugin-path DIR   also search DIR for plugins (repeatable; FLUMEN_PLUGIN_PATH works too)
  --set path=value    override a scene value, e.g. --set discretisation.spacing=0.002
  --version, --help
)";

struct Options {
  std::string command, target, out, log_level = "info", output_file;
  std::vector<std::string> sets, plugin_paths;
  int threads = 0;
  long steps = 200;
};

std::unique_ptr<tbb::global_control> limit_threads(int threads) {
  if (threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<std::size_t>(threads));
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + v[k];
  return s.empty() ? "-" : s;
}

int cmd_plugins(const Options& o) {
  const auto path = plugin_search_path(o.plugin_paths);
  PluginCatalog catalog(path);
  std::printf("plugin search path:\n");
  for (const auto& p : path) std::printf("  %s\n", p.c_str());
  std::printf("\n%-28s %-12s %s\n", "component", "kind", "library");
  for (const auto& e : catalog.entries())
    std::printf("%-28s %-12s %s\n    %s\n", e.info.name.c_str(), e.info.kind.c_str(),
                std::filesystem::path(e.library).filename().c_str(), e.info.summary.c_str());
  std::printf("\n%zu components\n", catalog.entries().size());
  return 0;
}

int cmd_describe(const Options& o) {
  PluginCatalog catalog(plugin_search_path(o.plugin_paths));
  const auto* e = catalog.find(o.target);
  if (!e) throw InputError(catalog.unknown_message(o.target, ""));
  std::printf("%s (%s)\n  %s\n  reference: %s\n  library: %s\n\n", e->info.name.c_str(),
              e->info.kind.c_str(), e->info.summary.c_str(), e->info.reference.c_str(),
              e->library.c_str());
  if (e->info.schema.empty()) {
    std::printf("  no parameters\n");
    return 0;
  }
  std::printf("  %-22s %-8s %-8s %-14s %-22s %s\n", "key", "type", "unit", "default", "range", "doc");
  for (const auto& s : e->info.schema) {
    std::string range;
    if (s.type == ParameterType::choice) {
      range = join(s.choices);
    } else if (std::isfinite(s.min) || std::isfinite(s.max)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "[%g, %g]", s.min, s.max);
      range = buf;
    } else {
      range = "-";
    }
    std::printf("  %-22s %-8s %-8s %-14s %-22s %s\n", s.key.c_str(), to_string(s.type), s.unit.c_str(),
                s.required ? "(required)" : format_value(s.default_value).c_str(), range.c_str(),
                s.doc.c_str());
  }
  return 0;
}

int cmd_plan(const Options& o) {
  const Scene scene = load_scene(o.target, o.sets);
  PluginCatalog catalog(plugin_search_path(o.plugin_paths));
  const auto sim = Simulation::create(scene, catalog);
  const Plan p = sim->plan();
  std::printf("scene %s: valid, %dD, %zu fluid and %zu wall particles\n", scene.file.c_str(),
              scene.dimension, p.fluid_particles, p.wall_particles);
  std::printf("h = %g m, support radius = %g m, reference sound speed = %g m/s\n\n", p.smoothing_length,
              p.support_radius, p.sound_speed);
  std::printf("libraries loaded:\n");
  for (const auto& l : p.libraries) std::printf("  %s\n", l.c_str());
  std::printf("\ncomponents:\n");
  for (const auto& [name, lib] : p.components)
    std::printf("  %-28s %s\n", name.c_str(), std::filesystem::path(lib).filename().c_str());
  std::printf("\nstages, in order (each rate evaluation runs boundary_motion..coupling):\n");
  std::string phase;
  for (const auto& s : p.stages) {
    if (s.phase != phase) std::printf("  [%s]\n", (phase = s.phase).c_str());
    std::printf("    %-26s %-24s reads: %s; writes: %s", s.name.c_str(), s.component.c_str(),
                join(s.reads).c_str(), join(s.writes).c_str());
    if (!s.accumulates.empty()) std::printf("; accumulates: %s", join(s.accumulates).c_str());
    std::printf("\n");
  }
  std::printf("\nfields:\n");
  for (const auto& [name, owner] : p.fields) std::printf("  %-20s (%s)\n", name.c_str(), owner.c_str());
  return 0;
}

int cmd_run(const Options& o) {
  const Scene scene = load_scene(o.target, o.sets);
  PluginCatalog catalog(plugin_search_path(o.plugin_paths));
  auto sim = Simulation::create(scene, catalog);
  const auto threads = limit_threads(o.threads);
  RunOptions ro;
  ro.out_dir = o.out;
  const RunSummary s = sim->run(ro);
  spdlog::info("finished: {} steps to t = {:.5f} s in {:.2f} s ({:.3e} particle-steps/s), state_hash {:016x}",
               s.steps, s.end_time, s.wall_seconds, s.particle_steps_per_second, s.state_hash);
  std::printf("output written to %s\n", s.out_dir.c_str());
  return 0;
}

int cmd_bench(const Options& o) {
  const Scene scene = load_scene(o.target, o.sets);
  PluginCatalog catalog(plugin_search_path(o.plugin_paths));
  auto sim = Simulation::create(scene, catalog);
  const auto threads = limit_threads(o.threads);
  RunOptions ro;
  ro.write_output = false;
  ro.max_steps = o.steps;
  ro.progress = false;
  const RunSummary s = sim->run(ro);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const double ns = 1e9 * s.wall_seconds / (double(s.particles) * std::max(1L, s.steps));
  std::printf("bench %s\n", scene.file.c_str());
  std::printf("  threads                      %d\n", o.threads > 0 ? o.threads : int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  std::printf("  particles (fluid + wall)     %zu (%zu fluid)\n", s.particles, s.fluid_particles);
  std::printf("  steps                        %ld (one step = one integrator step, with a neighbour\n"
              "                               rebuild at every rate evaluation)\n", s.steps);
  std::printf("  simulated time               %.6g s\n", s.end_time);
  std::printf("  wall time                    %.3f s\n", s.wall_seconds);
  std::printf("  neighbours per particle      %.1f\n", s.neighbours_per_particle);
  std::printf("  particle-steps per second    %.4g\n", s.particle_steps_per_second);
  std::printf("  ns per particle per step     %.1f\n", ns);
  if (s.end_time > 0)
    std::printf("  wall s per particle per simulated s  %.4g\n", s.wall_seconds / (s.particles * s.end_time));
  std::printf("  peak memory                  %.1f MiB (%.0f B per particle)\n", u.ru_maxrss / 1024.0,
              u.ru_maxrss * 1024.0 / s.particles);
  return 0;
}

int cmd_manifest(const Options& o) {
  const auto lib = load_plugin_library(std::filesystem::absolute(o.target).string());
  const std::string text = manifest_json(*lib);
  if (o.output_file.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
  } else {
    std::ofstream f(o.output_file);
    f << text;
    if (!f) throw InputError(o.output_file + ": cannot write manifest");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  po::options_description desc("options");
  desc.add_options()("help,h", "")("version", "")("out", po::value(&o.out), "")(
      "threads", po::value(&o.threads), "")("set", po::value(&o.sets)->composing(), "")(
      "log-level", po::value(&o.log_level), "")("plugin-path", po::value(&o.plugin_paths)->composing(), "")(
      "steps", po::value(&o.steps), "")("output,o", po::value(&o.output_file), "")(
      "command", po::value(&o.command), "")("target", po::value(&o.target), "");
  po::positional_options_description pos;
  pos.add("command", 1).add("target", 1);
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(desc).positional(pos).run(), vm);
    po::notify(vm);
    if (vm.count("version")) {
      std::printf("flumen %s (plugin ABI %d; %s)\n", FLUMEN_VERSION, FLUMEN_PLUGIN_ABI, FLUMEN_BUILD_TAG);
      return 0;
    }
    if (vm.count("help") || o.command.empty()) {
      std::fputs(kUsage, o.command.empty() && !vm.count("help") ? stderr : stdout);
      return o.command.empty() && !vm.count("help") ? 2 : 0;
    }
  } catch (const po::error& e) {
    std::fprintf(stderr, "flumen: error: %s\n%s", e.what(), kUsage);
    return 2;
  }
  spdlog::set_pattern("[%H:%M:%S %^%l%$] %v");
  const auto level = spdlog::level::from_str(o.log_level);
  if (level == spdlog::level::off && o.log_level != "off") {
    std::fprintf(stderr, "flumen: error: --log-level %s: expected trace, debug, info, warn, error or off\n",
                 o.log_level.c_str());
    return 2;
  }
  spdlog::set_level(level);
  try {
    const bool needs_target = o.command != "plugins";
    if (needs_target && o.target.empty())
      throw InputError("'" + o.command + "' needs an argument; see flumen --help");
    if (o.threads < 0) throw InputError("--threads " + std::to_string(o.threads) + ": must be >= 0");
    if (o.command == "run") return cmd_run(o);
    if (o.command == "plan") return cmd_plan(o);
    if (o.command == "plugins") return cmd_plugins(o);
    if (o.command == "describe") return cmd_describe(o);
    if (o.command == "bench") return cmd_bench(o);
    if (o.command == "manifest") return cmd_manifest(o);
    throw InputError("unknown command '" + o.command + "'; commands: run, plan, plugins, describe, bench, manifest");
  } catch (const InputError& e) {
    std::fprintf(stderr, "flumen: error: %s\n", e.what());
    return 2;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "flumen: error: run stopped: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flumen: error: %s\n", e.what());
    return 1;
  }
}
