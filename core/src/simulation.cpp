// The run: scene validation, plugin wiring, the plan of stages, the time loop and output.
#include "flumen/simulation.hpp"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <tbb/parallel_reduce.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "flumen/cell_linked_list.hpp"
#include "flumen/error.hpp"
#include "flumen/parallel.hpp"
#include "geometry.hpp"
#include "plugin_errors.hpp"
#include "vtk_writer.hpp"

namespace flumen {

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::boundary_motion:
      return "boundary_motion";
    case Phase::state:
      return "state";
    case Phase::rates:
      return "rates";
    case Phase::coupling:
      return "coupling";
    case Phase::post_step:
      return "post_step";
    case Phase::observe:
      return "observe";
  }
  return "?";
}

std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k) {
    h ^= p[k];
    h *= 1099511628211ull;
  }
  return h;
}

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double peak_memory_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  std::ostringstream os;
  if (t >= 3600) os << t / 3600 << "h";
  if (t >= 60) os << (t / 60) % 60 << "m";
  os << t % 60 << "s";
  return os.str();
}

template <int D>
std::string format_vec(const Vec<D>& v) {
  std::ostringstream os;
  os.precision(6);
  os << "(";
  for (int k = 0; k < D; ++k) os << (k ? ", " : "") << v[k];
  os << ")";
  return os.str();
}

// The component blocks of a scene, resolved against the catalog.
struct ResolvedComponent {
  std::string path, name;
  const CatalogEntry* entry = nullptr;
  Parameters params;
  bool enabled = true;  // "enabled": false: validated, not loaded, not run
};

template <int D>
class SimulationImpl final : public Simulation {
 public:
  SimulationImpl(const Scene& scene, const PluginCatalog& catalog);
  Plan plan() const override;
  RunSummary run(const RunOptions& options) override;
  std::uint64_t state_hash() const override;
  ParticleSnapshot snapshot() const override;

 private:
  std::vector<std::size_t> id_order() const;
  struct StageEntry {
    Stage<D> stage;
    std::string component;
    double seconds = 0;
    std::string path;  // JSON pointer of the component's block ("" for the core)
  };
  class Setup;

  const RegistryEntry& load(const ResolvedComponent& c, const PluginCatalog& catalog);
  ResolvedComponent resolve(const json& block, const std::string& path, const std::string& kind,
                            const PluginCatalog& catalog) const;
  void order_stages();
  void choose_frame_fields();
  void report_start(const std::string& out, bool writes, long max_steps);
  // After the first step: its dt and the number of steps it suggests.
  void report_first_step() const;
  void run_phase(Phase phase, double time);
  void evaluate_rates(double time);
  // Brings positions along periodic axes back into [min, max).
  void wrap_periodic();
  double time_step_limit();
  void guard() const;
  double total_mass() const;
  double total_energy() const;
  StepContext<D> step_context(double time);

  // Libraries first: destroyed after every object they created.
  std::vector<std::shared_ptr<LoadedLibrary>> libraries_;
  std::vector<std::pair<std::string, std::string>> component_libraries_;
  Scene scene_;
  SceneConstants constants_;
  std::unique_ptr<Kernel> kernel_;
  std::unique_ptr<EquationOfState> eos_;
  std::vector<std::unique_ptr<Component<D>>> components_;
  ParticleStore<D> particles_;
  CellLinkedList<D> cells_;
  NeighbourList neighbours_;
  std::vector<StageEntry> stages_;
  std::array<std::vector<std::size_t>, kPhaseCount> phase_stages_;
  struct LimitEntry {
    std::string name, path;
    TimeStepLimit<D> limit;
  };
  std::vector<LimitEntry> limits_;
  IntegratorFunction<D> integrator_;
  std::string integrator_name_, integrator_path_;
  // Set once an exception from plugin code has been given its place (stage, step), so
  // that an enclosing call (the integrator around a stage) does not place it again.
  bool error_placed_ = false;
  // "step 12 (t = 0.0105 s)": the place of a run error in time.
  std::string when() const;
  std::vector<std::pair<std::string, std::vector<std::string>>> probe_outputs_;
  struct SummaryFigure {
    std::string component, name, path;
    std::function<double()> value;
  };
  std::vector<SummaryFigure> summary_figures_;
  std::vector<std::unique_ptr<std::ofstream>> probe_files_;
  std::vector<FrameField> frame_fields_;  // /output/fields

  std::vector<std::string> object_names_;
  std::vector<WallSurface<D>> wall_surfaces_;
  bool wall_state_claimed_ = false;
  std::string wall_state_owner_;
  Vec<D> domain_lo_, domain_hi_;
  double end_time_ = 0, frame_interval_ = 0, progress_interval_ = 2;
  long max_steps_ = 0, reorder_interval_ = 1;
  bool write_probes_ = true;
  double time_ = 0, dt_ = 0, neighbour_seconds_ = 0;
  long step_ = 0;
  // Verlet list: positions at the last build, skin (m), and whether indices changed.
  std::vector<Vec<D>> reference_positions_;
  double skin_ = 0;
  bool list_stale_ = true;
  long list_builds_ = 0;
  bool list_outdated() const;
};

template <int D>
class SimulationImpl<D>::Setup final : public SetupContext<D> {
 public:
  Setup(SimulationImpl& sim, std::string name, std::string path)
      : sim_(sim), name_(std::move(name)), path_(std::move(path)) {}
  ParticleStore<D>& particles() override { return sim_.particles_; }
  const SceneConstants& constants() const override { return sim_.constants_; }
  const Kernel& kernel() const override { return *sim_.kernel_; }
  const EquationOfState& eos() const override { return *sim_.eos_; }
  const std::string& component_name() const override { return name_; }
  std::uint32_t object_index(const std::string& name) const override {
    for (std::size_t k = 0; k < sim_.object_names_.size(); ++k)
      if (sim_.object_names_[k] == name) return static_cast<std::uint32_t>(k);
    std::string known;
    for (const auto& n : sim_.object_names_) known += (known.empty() ? "" : ", ") + n;
    throw InputError("no geometry object is named '" + name + "'; objects: " + known);
  }
  void claim_wall_state() override {
    if (sim_.wall_state_claimed_)
      throw InputError(name_ + " and " + sim_.wall_state_owner_ +
                       " both set the wall pressure: name one wall method");
    sim_.wall_state_claimed_ = true;
    sim_.wall_state_owner_ = name_;
  }
  const std::vector<WallSurface<D>>& wall_surfaces() const override { return sim_.wall_surfaces_; }
  void add_stage(Stage<D> stage) override {
    sim_.stages_.push_back({std::move(stage), name_, 0.0, path_});
  }
  void add_time_step_limit(std::string name, TimeStepLimit<D> limit) override {
    sim_.limits_.push_back({name_ + ": " + name, path_, std::move(limit)});
  }
  void set_integrator(IntegratorFunction<D> integrator) override {
    if (sim_.integrator_)
      throw InputError(scene_error(sim_.scene_.file, "/integrator",
                                   name_ + " sets an integrator, but " + sim_.integrator_name_ +
                                       " already did; name only one"));
    sim_.integrator_ = std::move(integrator);
    sim_.integrator_name_ = name_;
    sim_.integrator_path_ = path_;
  }
  int add_probe_output(const std::string& probe, std::vector<std::string> columns) override {
    for (const auto& [n, c] : sim_.probe_outputs_)
      if (n == probe)
        throw InputError(
            scene_error(sim_.scene_.file, "/probes",
                        "two probes are named '" + probe + "'; give each its own name"));
    sim_.probe_outputs_.emplace_back(probe, std::move(columns));
    return static_cast<int>(sim_.probe_outputs_.size()) - 1;
  }
  void add_summary_figure(const std::string& name, std::function<double()> value) override {
    sim_.summary_figures_.push_back({name_, name, path_, std::move(value)});
  }

 private:
  SimulationImpl& sim_;
  std::string name_, path_;
};

template <int D>
ResolvedComponent SimulationImpl<D>::resolve(const json& block, const std::string& path,
                                             const std::string& kind,
                                             const PluginCatalog& catalog) const {
  if (!block.is_object() || !block.contains("type") || !block.at("type").is_string())
    throw InputError(
        scene_error(scene_.file, path,
                    "expected an object with a \"type\" naming a " +
                        (kind.empty() ? std::string("component") : kind + " component")));
  ResolvedComponent c;
  c.path = path;
  c.name = block.at("type").get<std::string>();
  c.entry = catalog.find(c.name);
  if (!c.entry)
    throw InputError(
        scene_error(scene_.file, path + "/type", catalog.unknown_message(c.name, kind)));
  const std::string& k = c.entry->info.kind;
  if (!kind.empty() && k != kind)
    throw InputError(scene_error(scene_.file, path + "/type",
                                 "'" + c.name + "' is a " + k + " component, expected a " + kind));
  if (kind.empty() && (k == "kernel" || k == "eos" || k == "integrator" || k == "probe"))
    throw InputError(scene_error(scene_.file, path + "/type",
                                 "'" + c.name + "' is a " + k + " component: name it under /" +
                                     (k == "probe" ? std::string("probes") : k)));
  // "enabled": false keeps a component in the scene, validated, but neither loads its
  // library nor runs it (components and probes only).
  if (block.contains("enabled")) {
    if (!block.at("enabled").is_boolean())
      throw InputError(scene_error(scene_.file, path + "/enabled", "expected true or false"));
    if (kind == "kernel" || kind == "eos" || kind == "integrator")
      throw InputError(scene_error(scene_.file, path + "/enabled",
                                   "the " + kind + " cannot be disabled; name another one"));
    c.enabled = block.at("enabled").get<bool>();
  }
  c.params = validate_parameters(c.entry->info.schema, block, scene_.file, path, c.name,
                                 scene_.dimension, {"type", "enabled"});
  return c;
}

template <int D>
const RegistryEntry& SimulationImpl<D>::load(const ResolvedComponent& c,
                                             const PluginCatalog& catalog) {
  std::shared_ptr<LoadedLibrary> lib;
  try {
    lib = catalog.load(*c.entry);
  } catch (const InputError& e) {
    throw InputError(scene_error(scene_.file, c.path + "/type", c.name + ": " + e.what()));
  }
  if (std::find(libraries_.begin(), libraries_.end(), lib) == libraries_.end())
    libraries_.push_back(lib);
  component_libraries_.emplace_back(c.name, lib->path);
  return *lib->registry.find(c.name);
}

template <int D>
SimulationImpl<D>::SimulationImpl(const Scene& scene, const PluginCatalog& catalog)
    : scene_(scene) {
  const auto& r = scene_.root;
  const std::string& file = scene_.file;
  auto section = [&](const char* key, const Schema& schema,
                     const std::vector<std::string>& ignored = {"type"}) {
    const json empty = json::object();
    return validate_parameters(schema, r.contains(key) ? r.at(key) : empty, file,
                               std::string("/") + key, "", D, ignored);
  };
  const Parameters fluid = section("fluid", fluid_schema());
  const Parameters disc = section("discretisation", discretisation_schema());
  const Parameters domain = section("domain", domain_schema());
  const Parameters output = section("output", output_schema(), {"fields"});
  const Parameters run = section("run", run_schema());
  const auto geometry = parse_geometry(scene_);
  for (const auto& o : geometry) object_names_.push_back(o.name);

  // Every component block is validated against its manifest schema before any
  // library is loaded.
  const ResolvedComponent kernel_c = resolve(r.at("kernel"), "/kernel", "kernel", catalog);
  const ResolvedComponent eos_c = resolve(r.at("eos"), "/eos", "eos", catalog);
  const ResolvedComponent integ_c =
      resolve(r.at("integrator"), "/integrator", "integrator", catalog);
  std::vector<ResolvedComponent> others;
  if (r.contains("components"))
    for (std::size_t k = 0; k < r.at("components").size(); ++k)
      others.push_back(
          resolve(r.at("components")[k], "/components/" + std::to_string(k), "", catalog));
  if (r.contains("probes"))
    for (std::size_t k = 0; k < r.at("probes").size(); ++k)
      others.push_back(
          resolve(r.at("probes")[k], "/probes/" + std::to_string(k), "probe", catalog));
  others.erase(std::remove_if(others.begin(), others.end(),
                              [](const ResolvedComponent& c) { return !c.enabled; }),
               others.end());
  for (std::size_t a = 0; a < others.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (others[a].name == others[b].name && others[a].entry->info.kind != "probe")
        throw InputError(
            scene_error(file, others[a].path + "/type",
                        "'" + others[a].name + "' is already named at " + others[b].path));

  constants_.dimension = D;
  constants_.spacing = disc.number("spacing");
  constants_.smoothing_length = disc.number("smoothing_ratio") * constants_.spacing;
  constants_.density = fluid.number("density");
  const auto& g = fluid.vector("gravity");
  if (g.empty()) {
    constants_.gravity = {0, 0, 0};
    constants_.gravity[D - 1] = -9.81;
  } else {
    if (static_cast<int>(g.size()) != D)
      throw InputError(
          scene_error(file, "/fluid/gravity", "expected " + std::to_string(D) + " numbers"));
    for (int k = 0; k < D; ++k) constants_.gravity[k] = g[k];
  }
  constants_.fluid_height = fluid_height(geometry, D);
  const double gnorm = std::sqrt(constants_.gravity[0] * constants_.gravity[0] +
                                 constants_.gravity[1] * constants_.gravity[1] +
                                 constants_.gravity[2] * constants_.gravity[2]);
  constants_.expected_speed = fluid.number("expected_speed") > 0
                                  ? fluid.number("expected_speed")
                                  : std::sqrt(2 * gnorm * constants_.fluid_height);
  for (int k = 0; k < D; ++k) {
    domain_lo_[k] = domain.vector("min")[k];
    domain_hi_[k] = domain.vector("max")[k];
    if (!(domain_hi_[k] > domain_lo_[k]))
      throw InputError(scene_error(file, "/domain/max", "max must exceed min along every axis"));
  }
  for (char axis : domain.string("periodic")) {
    const int k = axis == 'x' ? 0 : axis == 'y' ? 1 : axis == 'z' ? 2 : 3;
    if (k >= D || constants_.period[k] > 0)
      throw InputError(scene_error(file, "/domain/periodic",
                                   std::string("'") + axis + "' is not an axis of a " +
                                       std::to_string(D) + "D scene, or repeats; use letters of " +
                                       (D == 2 ? "\"xy\"" : "\"xyz\"")));
    constants_.period[k] = domain_hi_[k] - domain_lo_[k];
  }
  end_time_ = run.number("end_time");
  max_steps_ = run.integer("max_steps");
  reorder_interval_ = run.integer("reorder_interval");
  progress_interval_ = run.number("progress_interval");
  frame_interval_ = output.number("frame_interval");
  write_probes_ = output.boolean("probes");

  const auto& kernel_entry = load(kernel_c, catalog);
  try {
    kernel_ = kernel_entry.make_kernel(kernel_c.params, constants_);
    constants_.support_radius = kernel_->support_factor() * constants_.smoothing_length;
  } catch (...) {
    rethrow_setup_error(file, kernel_c.path, kernel_c.name);
  }
  const auto& eos_entry = load(eos_c, catalog);
  try {
    eos_ = eos_entry.make_eos(eos_c.params, constants_);
  } catch (...) {
    rethrow_setup_error(file, eos_c.path, eos_c.name);
  }

  const int layers =
      static_cast<int>(std::ceil(constants_.support_radius / constants_.spacing - 1e-9));
  build_particles<D>(geometry, constants_, *eos_, layers, particles_);
  wall_surfaces_ = build_wall_surfaces<D>(geometry, constants_.spacing);
  for (std::size_t i = 0; i < particles_.size(); ++i)
    for (int k = 0; k < D; ++k)
      if (particles_.position()[i][k] < domain_lo_[k] ||
          particles_.position()[i][k] > domain_hi_[k] ||
          (constants_.period[k] > 0 && particles_.position()[i][k] >= domain_hi_[k]))
        throw InputError(scene_error(file, "/domain",
                                     "particle at " + format_vec<D>(particles_.position()[i]) +
                                         " lies outside the domain; enlarge it"));
  skin_ = disc.number("neighbour_skin") * constants_.smoothing_length;
  try {
    cells_.configure(domain_lo_, domain_hi_, constants_.support_radius + skin_, constants_.period);
  } catch (const InputError& e) {
    throw InputError(scene_error(file, "/domain", e.what()));
  }

  // Core stage: reset of the rates to gravity for fluid particles (rates phase); the
  // equation-of-state stage is added after the components (it skips walls whose
  // state a boundary component sets).
  stages_.push_back({Stage<D>{"reset_rates",
                              Phase::rates,
                              {"kind"},
                              {"acceleration@fluid", "density_rate"},
                              {},
                              [this](StepContext<D>& c) {
                                auto a = c.particles.acceleration();
                                auto d = c.particles.density_rate();
                                auto kind = c.particles.kind();
                                const Vec<D> g = constants_.gravity_vector<D>();
                                for_each_particle(a.size(), [&](std::size_t i) {
                                  if (kind[i] == kFluid) a[i] = g;
                                  d[i] = 0;
                                });
                              }},
                     "core", 0.0, ""});

  auto make = [&](const ResolvedComponent& c) {
    const RegistryEntry& e = load(c, catalog);
    Setup setup(*this, c.name, c.path);
    try {
      if constexpr (D == 2)
        components_.push_back(e.make_2d(c.params));
      else
        components_.push_back(e.make_3d(c.params));
      components_.back()->setup(setup);
    } catch (...) {
      rethrow_setup_error(file, c.path, c.name);
    }
  };
  make(integ_c);
  if (!integrator_)
    throw InputError(
        scene_error(file, "/integrator", integ_c.name + " did not provide an integrator"));
  for (const auto& c : others) make(c);
  const bool fluid_only = wall_state_claimed_;
  stages_.push_back({Stage<D>{"equation_of_state",
                              Phase::state,
                              {fluid_only ? "density@fluid" : "density", "kind"},
                              {fluid_only ? "pressure@fluid" : "pressure"},
                              {},
                              [this, fluid_only](StepContext<D>& c) {
                                auto rho = c.particles.density();
                                auto p = c.particles.pressure();
                                const auto kind = c.particles.kind();
                                for_each_block(rho.size(), [&](std::size_t b, std::size_t e) {
                                  if (!fluid_only) {
                                    c.eos.pressure(rho.subspan(b, e - b), p.subspan(b, e - b));
                                    return;
                                  }
                                  for (std::size_t i = b; i < e; ++i)  // runs of fluid particles
                                    if (kind[i] == kFluid) {
                                      std::size_t j = i;
                                      while (j < e && kind[j] == kFluid) ++j;
                                      c.eos.pressure(rho.subspan(i, j - i), p.subspan(i, j - i));
                                      i = j;
                                    }
                                });
                              }},
                     eos_c.name, 0.0, eos_c.path});
  choose_frame_fields();
  order_stages();
}

template <int D>
void SimulationImpl<D>::choose_frame_fields() {
  // /output/fields: further columns for the frames, by name, or "all" of them. The
  // frames always hold position, velocity, density, pressure, kind, id and group.
  const auto& r = scene_.root;
  if (!r.contains("output") || !r.at("output").contains("fields")) return;
  const json& fields = r.at("output").at("fields");
  static const std::vector<std::string> always = {"position", "velocity", "density", "pressure",
                                                  "kind",     "id",       "group"};
  std::vector<FrameField> available;
  for (const auto& f : particles_.fields()) {
    if (std::find(always.begin(), always.end(), f.name) != always.end()) continue;
    available.push_back(
        {f.name, f.vector,
         f.vector ? particles_.find_vector(f.name).index : particles_.find_scalar(f.name).index});
  }
  std::string names;
  for (const auto& f : available) names += (names.empty() ? "" : ", ") + f.name;
  if (names.empty()) names = "none";
  if (fields.is_string() && fields.get<std::string>() == "all") {
    frame_fields_ = available;
    return;
  }
  if (!fields.is_array())
    throw InputError(scene_error(scene_.file, "/output/fields",
                                 "expected a list of field names or \"all\"; fields of this "
                                 "scene: " +
                                     names));
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const std::string at = "/output/fields/" + std::to_string(k);
    if (!fields[k].is_string())
      throw InputError(scene_error(scene_.file, at, "expected a field name"));
    const std::string name = fields[k].get<std::string>();
    if (std::find(always.begin(), always.end(), name) != always.end()) continue;
    auto it = std::find_if(available.begin(), available.end(),
                           [&](const FrameField& f) { return f.name == name; });
    if (it == available.end())
      throw InputError(scene_error(scene_.file, at,
                                   "unknown field '" + name + "'; fields of this scene: " + names +
                                       " (always written: position, velocity, density, "
                                       "pressure, kind, id, group)"));
    if (std::none_of(frame_fields_.begin(), frame_fields_.end(),
                     [&](const FrameField& f) { return f.name == name; }))
      frame_fields_.push_back(*it);
  }
}

template <int D>
void SimulationImpl<D>::order_stages() {
  // Every field a stage reads must exist. Within a phase, for each field: plain
  // writers run first, then stages that update it (list it in both reads and writes,
  // e.g. a wall-only override) or accumulate into it, then plain readers. Two plain
  // writers of one field in one phase are an error.
  for (const auto& s : stages_)
    for (const auto& f : s.stage.reads)
      if (!particles_.has_field(f.substr(0, f.find('@'))))
        throw InputError(scene_error(scene_.file, "/components",
                                     "stage '" + s.stage.name + "' of " + s.component +
                                         " reads field '" + f +
                                         "' that no named component provides"));
  // "x@g" overlaps "x" and "x@g"; "x" overlaps every "x@...".
  auto overlap = [](const std::string& a, const std::string& b) {
    const auto pa = a.find('@'), pb = b.find('@');
    if (a.substr(0, pa) != b.substr(0, pb)) return false;
    return pa == std::string::npos || pb == std::string::npos || a.substr(pa) == b.substr(pb);
  };
  auto has = [&](const std::vector<std::string>& v, const std::string& f) {
    return std::any_of(v.begin(), v.end(), [&](const std::string& x) { return overlap(x, f); });
  };
  auto plain_writer = [&](const Stage<D>& s, const std::string& f) {
    return has(s.writes, f) && !has(s.reads, f);
  };
  auto modifier = [&](const Stage<D>& s, const std::string& f) {
    return has(s.accumulates, f) || (has(s.writes, f) && has(s.reads, f));
  };
  auto plain_reader = [&](const Stage<D>& s, const std::string& f) {
    return has(s.reads, f) && !has(s.writes, f) && !has(s.accumulates, f);
  };
  std::vector<StageEntry> ordered;
  for (int ph = 0; ph < kPhaseCount; ++ph) {
    std::vector<std::size_t> in;
    for (std::size_t k = 0; k < stages_.size(); ++k)
      if (static_cast<int>(stages_[k].stage.phase) == ph) in.push_back(k);
    for (std::size_t a = 0; a < in.size(); ++a)
      for (std::size_t b = 0; b < a; ++b)
        for (const auto& f : stages_[in[a]].stage.writes)
          if (plain_writer(stages_[in[a]].stage, f) && plain_writer(stages_[in[b]].stage, f))
            throw InputError(scene_error(
                scene_.file, "/components",
                "field '" + f + "' is written in phase " + to_string(static_cast<Phase>(ph)) +
                    " by both " + stages_[in[b]].component + " (" + stages_[in[b]].stage.name +
                    ") and " + stages_[in[a]].component + " (" + stages_[in[a]].stage.name + ")"));
    auto before = [&](const Stage<D>& a, const Stage<D>& b) {  // must a run before b?
      auto fields = a.writes;
      fields.insert(fields.end(), a.accumulates.begin(), a.accumulates.end());
      for (const auto& f : fields) {
        if (plain_writer(a, f) && (modifier(b, f) || plain_reader(b, f))) return true;
        if (modifier(a, f) && plain_reader(b, f)) return true;
      }
      return false;
    };
    std::vector<bool> done(in.size(), false);
    for (std::size_t placed = 0; placed < in.size(); ++placed) {
      std::size_t pick = in.size();
      for (std::size_t a = 0; a < in.size() && pick == in.size(); ++a) {
        if (done[a]) continue;
        bool ready = true;
        for (std::size_t b = 0; b < in.size() && ready; ++b)
          if (!done[b] && b != a && before(stages_[in[b]].stage, stages_[in[a]].stage))
            ready = false;
        if (ready) pick = a;
      }
      if (pick == in.size())
        throw InputError(scene_error(scene_.file, "/components",
                                     std::string("stages of phase ") +
                                         to_string(static_cast<Phase>(ph)) +
                                         " depend on each other in a cycle"));
      done[pick] = true;
      ordered.push_back(std::move(stages_[in[pick]]));
    }
  }
  stages_ = std::move(ordered);
  for (auto& v : phase_stages_) v.clear();
  for (std::size_t k = 0; k < stages_.size(); ++k)
    phase_stages_[static_cast<int>(stages_[k].stage.phase)].push_back(k);
}

template <int D>
StepContext<D> SimulationImpl<D>::step_context(double time) {
  StepContext<D> c{particles_, neighbours_, cells_, constants_, *kernel_,
                   *eos_,      time,        dt_,    step_,      {}};
  c.write_probe = [this](int probe, std::span<const double> values) {
    if (!write_probes_ || probe < 0 || probe >= static_cast<int>(probe_files_.size()) ||
        !probe_files_[probe])
      return;
    auto& out = *probe_files_[probe];
    out << time_;
    for (double v : values) out << ',' << v;
    out << '\n';
  };
  return c;
}

template <int D>
void SimulationImpl<D>::run_phase(Phase phase, double time) {
  auto ctx = step_context(time);
  for (std::size_t k : phase_stages_[static_cast<int>(phase)]) {
    auto& entry = stages_[k];
    const auto t0 = Clock::now();
    try {
      entry.stage.run(ctx);
    } catch (...) {
      error_placed_ = true;
      rethrow_run_error(scene_.file, entry.path,
                        when() + ", stage '" + entry.stage.name + "' of " + entry.component + " (" +
                            to_string(phase) + ")");
    }
    entry.seconds += seconds_since(t0);
  }
}

template <int D>
void SimulationImpl<D>::report_start(const std::string& out, bool writes, long max_steps) {
  // One block before the first step: what is being simulated, how finely, how long it
  // will take in steps, and where the results go.
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) fluid += particles_.kind()[i] == kFluid;
  spdlog::info("scene {} ({}, {}D): {} particles, {} fluid and {} wall, in {} objects", scene_.name,
               scene_.file, D, particles_.size(), fluid, particles_.size() - fluid,
               object_names_.size());
  spdlog::info(
      "dp = {:.4g} m, h = {:.4g} m, support {:.4g} m, c0 = {:.4g} m/s, end time {:.4g} s{}",
      constants_.spacing, constants_.smoothing_length, constants_.support_radius,
      eos_->reference_sound_speed(), end_time_,
      max_steps > 0 ? fmt::format(" or {} steps", max_steps) : std::string());
  if (!writes) return;
  std::string probes;
  if (write_probes_)
    for (const auto& [name, columns] : probe_outputs_)
      probes += (probes.empty() ? "" : ", ") + name;
  spdlog::info("output: {}/ ({}; probes: {})", out,
               frame_interval_ > 0 ? fmt::format("a frame every {:.4g} s", frame_interval_)
                                   : std::string("no frames"),
               probes.empty() ? std::string("none") : probes);
}

template <int D>
void SimulationImpl<D>::report_first_step() const {
  const double steps = dt_ > 0 ? (end_time_ - time_) / dt_ : 0;
  spdlog::info("first dt = {:.3e} s: about {:.0f} more steps at this dt", dt_, steps);
}

template <int D>
std::string SimulationImpl<D>::when() const {
  std::ostringstream os;
  os.precision(6);
  os << "step " << step_ << " (t = " << time_ << " s)";
  return os.str();
}

template <int D>
bool SimulationImpl<D>::list_outdated() const {
  if (list_stale_ || skin_ <= 0) return true;
  // Rebuild once some particle has moved half the skin: no pair can then have
  // crossed into the support unseen (Verlet 1967).
  const auto x = particles_.position();
  const double limit = 0.25 * skin_ * skin_;
  const double d2 = reduce_max(
      x.size(), 0.0, [&](std::size_t i) { return (x[i] - reference_positions_[i]).squaredNorm(); });
  return d2 > limit;
}

template <int D>
void SimulationImpl<D>::wrap_periodic() {
  if (!constants_.periodic()) return;
  auto x = particles_.position();
  for_each_particle(x.size(), [&](std::size_t i) {
    for (int k = 0; k < D; ++k) {
      const double L = constants_.period[k];
      if (L == 0 || !std::isfinite(x[i][k])) continue;
      if (x[i][k] < domain_lo_[k] || x[i][k] >= domain_hi_[k]) {
        x[i][k] = domain_lo_[k] + std::fmod(x[i][k] - domain_lo_[k], L);
        if (x[i][k] < domain_lo_[k]) x[i][k] += L;
        if (x[i][k] >= domain_hi_[k]) x[i][k] -= L;  // fmod round-off at the edge
      }
    }
  });
}

template <int D>
void SimulationImpl<D>::evaluate_rates(double time) {
  run_phase(Phase::boundary_motion, time);
  const auto t0 = Clock::now();
  wrap_periodic();
  const auto x = particles_.position();
  if (list_outdated()) {
    cells_.build(x);
    cells_.find_neighbours(x, constants_.support_radius + skin_, *kernel_,
                           constants_.smoothing_length, neighbours_, particles_.kind());
    reference_positions_.assign(x.begin(), x.end());
    list_stale_ = false;
    ++list_builds_;
  } else {
    CellLinkedList<D>::refresh_pairs(x, *kernel_, constants_.smoothing_length, neighbours_);
  }
  neighbour_seconds_ += seconds_since(t0);
  run_phase(Phase::state, time);
  run_phase(Phase::rates, time);
  run_phase(Phase::coupling, time);
}

template <int D>
double SimulationImpl<D>::time_step_limit() {
  // Monaghan & Kos (1999) as in DualSPHysics DtVariable: force condition sqrt(h/|a|)
  // and acoustic condition h / max(c0, 10 v_max); components add their own limits.
  const double h = constants_.smoothing_length;
  auto a = particles_.acceleration();
  auto u = particles_.velocity();
  auto kind = particles_.kind();
  const double amax = reduce_max(
      a.size(), 0.0, [&](std::size_t i) { return kind[i] == kFluid ? a[i].norm() : 0.0; });
  const double vmax = reduce_max(
      u.size(), 0.0, [&](std::size_t i) { return kind[i] == kFluid ? u[i].norm() : 0.0; });
  double dt = h / std::max(eos_->reference_sound_speed(), 10 * vmax);
  if (amax > 0) dt = std::min(dt, std::sqrt(h / amax));
  for (const auto& l : limits_) {
    try {
      dt = std::min(dt, l.limit(particles_));
    } catch (...) {
      error_placed_ = true;
      rethrow_run_error(scene_.file, l.path, when() + ", time-step limit " + l.name);
    }
  }
  return dt;
}

template <int D>
void SimulationImpl<D>::guard() const {
  const auto x = particles_.position();
  const auto u = particles_.velocity();
  const auto rho = particles_.density();
  const auto p = particles_.pressure();
  const auto kind = particles_.kind();
  const std::size_t n = particles_.size();
  auto bad = [&](std::size_t i) {
    if (!std::isfinite(rho[i]) || !std::isfinite(p[i])) return true;
    if (kind[i] != kFluid) return false;
    for (int k = 0; k < D; ++k)
      if (!std::isfinite(x[i][k]) || !std::isfinite(u[i][k]) ||
          (constants_.period[k] == 0 && (x[i][k] < domain_lo_[k] || x[i][k] > domain_hi_[k])))
        return true;
    return false;
  };
  const std::size_t first = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, kParticleGrain), n,
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t m) {
        for (std::size_t i = r.begin(); i != r.end() && i < m; ++i)
          if (bad(i)) return std::min(m, i);
        return m;
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); });
  if (first == n) return;
  const std::size_t i = first;
  std::ostringstream os;
  os.precision(6);
  os << "step " << step_ << " (t = " << time_ << " s): particle id " << particles_.id()[i] << " ("
     << (kind[i] == kFluid ? "fluid" : "wall") << ") ";
  auto finite = [](const Vec<D>& v) { return v.allFinite(); };
  if (!std::isfinite(rho[i]))
    os << "has non-finite density = " << rho[i];
  else if (!std::isfinite(p[i]))
    os << "has non-finite pressure = " << p[i];
  else if (!finite(x[i]))
    os << "has non-finite position = " << format_vec<D>(x[i]);
  else if (!finite(u[i]))
    os << "has non-finite velocity = " << format_vec<D>(u[i]);
  else
    os << "left the domain: position = " << format_vec<D>(x[i])
       << ", domain = " << format_vec<D>(domain_lo_) << " to " << format_vec<D>(domain_hi_);
  os << "; the time step may be too large (dt = " << dt_ << " s) or the case unstable";
  throw SimulationError(os.str());
}

template <int D>
double SimulationImpl<D>::total_mass() const {
  double m = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (particles_.kind()[i] == kFluid) m += particles_.mass()[i];
  return m;
}

template <int D>
double SimulationImpl<D>::total_energy() const {
  // E = sum m (|u|^2/2 - g.x + e(rho)) over fluid particles (PHYSICS.md 9.4).
  const Vec<D> g = constants_.gravity_vector<D>();
  double e = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.kind()[i] != kFluid) continue;
    const double m = particles_.mass()[i];
    e += m * (0.5 * particles_.velocity()[i].squaredNorm() - g.dot(particles_.position()[i]) +
              eos_->elastic_energy(particles_.density()[i]));
  }
  return e;
}

template <int D>
std::vector<std::size_t> SimulationImpl<D>::id_order() const {
  std::vector<std::size_t> idx(particles_.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) { return particles_.id()[a] < particles_.id()[b]; });
  return idx;
}

template <int D>
ParticleSnapshot SimulationImpl<D>::snapshot() const {
  ParticleSnapshot s;
  s.time = time_;
  for (std::size_t i : id_order()) {
    s.id.push_back(particles_.id()[i]);
    s.kind.push_back(particles_.kind()[i]);
    std::array<double, 3> x{0, 0, 0}, u{0, 0, 0};
    for (int k = 0; k < D; ++k)
      x[k] = particles_.position()[i][k], u[k] = particles_.velocity()[i][k];
    s.position.push_back(x);
    s.velocity.push_back(u);
    s.density.push_back(particles_.density()[i]);
    s.pressure.push_back(particles_.pressure()[i]);
    s.mass.push_back(particles_.mass()[i]);
  }
  return s;
}

template <int D>
std::uint64_t SimulationImpl<D>::state_hash() const {
  const auto idx = id_order();
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i : idx) {
    h = fnv1a(&particles_.id()[i], sizeof(std::uint64_t), h);
    h = fnv1a(particles_.position()[i].data(), sizeof(double) * D, h);
    h = fnv1a(particles_.velocity()[i].data(), sizeof(double) * D, h);
    h = fnv1a(&particles_.density()[i], sizeof(double), h);
  }
  return h;
}

template <int D>
Plan SimulationImpl<D>::plan() const {
  Plan p;
  for (const auto& l : libraries_) p.libraries.push_back(l->path);
  p.components = component_libraries_;
  auto add = [&](const StageEntry& s) {
    p.stages.push_back({to_string(s.stage.phase), s.stage.name, s.component, s.stage.reads,
                        s.stage.writes, s.stage.accumulates});
  };
  for (int ph = 0; ph < kPhaseCount; ++ph) {
    if (ph == static_cast<int>(Phase::state))
      p.stages.push_back(
          {"neighbours", "cell_linked_list", "core", {"position"}, {"neighbour_list"}, {}});
    if (ph == static_cast<int>(Phase::post_step))
      p.stages.push_back({"integrate",
                          "integrator",
                          integrator_name_,
                          {"acceleration", "density_rate"},
                          {"position", "velocity", "density"},
                          {}});
    for (std::size_t k : phase_stages_[ph]) add(stages_[k]);
  }
  p.stages.push_back({"output",
                      "frames_and_probes",
                      "core",
                      {"position", "velocity", "density", "pressure"},
                      {},
                      {}});
  for (const auto& f : particles_.fields()) p.fields.emplace_back(f.name, f.owner);
  for (std::size_t i = 0; i < particles_.size(); ++i)
    (particles_.kind()[i] == kFluid ? p.fluid_particles : p.wall_particles)++;
  p.smoothing_length = constants_.smoothing_length;
  p.support_radius = constants_.support_radius;
  p.sound_speed = eos_->reference_sound_speed();
  return p;
}

template <int D>
RunSummary SimulationImpl<D>::run(const RunOptions& options) {
  namespace fs = std::filesystem;
  RunSummary s;
  const long max_steps = options.max_steps > 0 ? options.max_steps : max_steps_;
  const std::string out = options.out_dir.empty() ? "results/" + scene_.name : options.out_dir;
  s.out_dir = out;
  std::unique_ptr<PvdCollection> pvd;
  long frame = 0;
  if (options.write_output) {
    std::error_code ec;
    fs::create_directories(fs::path(out) / "frames", ec);
    if (write_probes_ && !probe_outputs_.empty())
      fs::create_directories(fs::path(out) / "probes", ec);
    if (ec) throw InputError(out + ": cannot create output directory: " + ec.message());
    if (write_probes_)
      for (const auto& [name, columns] : probe_outputs_) {
        auto f = std::make_unique<std::ofstream>(fs::path(out) / "probes" / (name + ".csv"));
        f->precision(10);
        *f << "t";
        for (const auto& c : columns) *f << ',' << c;
        *f << '\n';
        probe_files_.push_back(std::move(f));
      }
    if (frame_interval_ > 0)
      pvd = std::make_unique<PvdCollection>((fs::path(out) / "particles.pvd").string());
  }
  double output_seconds = 0;
  auto write_frame = [&]() {
    if (!pvd) return;
    const auto t0 = Clock::now();
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06ld.vtp", frame++);
    write_vtp_frame<D>((fs::path(out) / "frames" / name).string(), particles_, time_,
                       frame_fields_);
    pvd->add(time_, std::string("frames/") + name);
    output_seconds += seconds_since(t0);
  };

  IntegratorContext<D> ictx{particles_, constants_, 0.0, 0, {}, {}};
  ictx.evaluate_rates = [this](double t) { evaluate_rates(t); };
  ictx.time_step = [this]() { return time_step_limit(); };

  s.min_dt = INFINITY;
  double next_frame = frame_interval_;
  auto wall0 = Clock::now();
  auto last_progress = wall0;
  long last_progress_step = 0;
  // Any exception (a guard, or plugin code already given its place) stops the run;
  // what was written stays, summary.json records the failure, then it is rethrown.
  std::exception_ptr failure;
  auto fail = [&](std::exception_ptr e) {
    if (failure) return;
    failure = e;
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      s.status = std::string("failed: ") + x.what();
    } catch (...) {
      s.status = "failed: unknown exception";
    }
  };
  try {
    // Initial state: pressure from the EOS (and any boundary state) before frame 0.
    cells_.build(particles_.position());
    particles_.permute(cells_.order());
    list_stale_ = true;
    evaluate_rates(time_);
    run_phase(Phase::observe, time_);
    if (options.progress) report_start(out, options.write_output, max_steps);
    write_frame();
    s.mass_start = total_mass();
    s.energy_start = total_energy();
    // Stage times count the time loop only, not the initial evaluation.
    for (auto& st : stages_) st.seconds = 0;
    neighbour_seconds_ = 0;
    list_builds_ = 0;
    wall0 = last_progress = Clock::now();
    while (time_ < end_time_ * (1 - 1e-12) && (max_steps == 0 || step_ < max_steps)) {
      if (step_ % reorder_interval_ == 0 && list_outdated()) {
        // Reorder by cell only when the neighbour list must be rebuilt anyway.
        const auto t0 = Clock::now();
        cells_.build(particles_.position());
        particles_.permute(cells_.order());
        list_stale_ = true;
        neighbour_seconds_ += seconds_since(t0);
      }
      ictx.time = time_;
      ictx.step = step_;
      try {
        dt_ = integrator_(ictx);
      } catch (...) {
        if (error_placed_) throw;
        rethrow_run_error(scene_.file, integrator_path_,
                          when() + ", integrator " + integrator_name_);
      }
      wrap_periodic();
      time_ += dt_;
      ++step_;
      s.min_dt = std::min(s.min_dt, dt_);
      s.max_dt = std::max(s.max_dt, dt_);
      if (step_ == 1 && options.progress) report_first_step();
      run_phase(Phase::post_step, time_);
      guard();
      run_phase(Phase::observe, time_);
      if (frame_interval_ > 0 && time_ >= next_frame * (1 - 1e-9)) {
        write_frame();
        while (next_frame <= time_ * (1 + 1e-9)) next_frame += frame_interval_;
      }
      if (options.progress && seconds_since(last_progress) >= progress_interval_) {
        const double el = seconds_since(last_progress);
        const double rate = (step_ - last_progress_step) / el;
        const double sim_rate = dt_ * rate;
        spdlog::info("t = {:.5f} / {:.5f} s, dt = {:.3e} s, step {}, {:.0f} steps/s, ETA {}", time_,
                     end_time_, dt_, step_, rate, format_duration((end_time_ - time_) / sim_rate));
        last_progress = Clock::now();
        last_progress_step = step_;
      }
    }
  } catch (...) {
    fail(std::current_exception());
  }
  s.wall_seconds = seconds_since(wall0);
  for (auto& f : probe_files_) f->flush();
  s.steps = step_;
  s.end_time = time_;
  s.particles = particles_.size();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    s.fluid_particles += particles_.kind()[i] == kFluid;
  s.particle_steps_per_second =
      s.wall_seconds > 0 ? s.particles * double(s.steps) / s.wall_seconds : 0;
  s.neighbours_per_particle =
      particles_.size() ? double(neighbours_.pair_count()) / particles_.size() : 0;
  s.mass_end = total_mass();
  s.energy_end = total_energy();
  s.state_hash = state_hash();
  s.neighbour_list_builds = list_builds_;
  s.stage_times.push_back({"neighbours (core)", neighbour_seconds_});
  double in_stages = neighbour_seconds_;
  for (const auto& st : stages_) {
    s.stage_times.push_back(
        {st.stage.name + " (" + st.component + ", " + to_string(st.stage.phase) + ")", st.seconds});
    in_stages += st.seconds;
  }
  s.stage_times.push_back({"output (core)", output_seconds});
  s.stage_times.push_back({"integration and other (" + integrator_name_ + ")",
                           std::max(0.0, s.wall_seconds - in_stages - output_seconds)});
  // The full table at debug level (and in summary.json); at info, the costliest three.
  spdlog::debug("stage times over {} steps:", s.steps);
  for (const auto& st : s.stage_times)
    spdlog::debug("  {:>9.3f} s  {:5.1f} %  {}", st.seconds,
                  100 * st.seconds / std::max(s.wall_seconds, 1e-12), st.name);
  // The same per phase, with the core's own parts (neighbour search, output, the rest).
  std::array<double, kPhaseCount> phase{};
  for (const auto& st : stages_) phase[static_cast<int>(st.stage.phase)] += st.seconds;
  s.phase_times.push_back({"neighbour search", neighbour_seconds_});
  for (int k = 0; k < kPhaseCount; ++k)
    s.phase_times.push_back({to_string(static_cast<Phase>(k)), phase[k]});
  s.phase_times.push_back({"output", output_seconds});
  s.phase_times.push_back({"integration and other", s.stage_times.back().seconds});
  spdlog::info("phase times: {}", [&] {
    std::string t;
    for (const auto& p : s.phase_times)
      if (p.seconds > 0 || p.name == "neighbour search")
        t += fmt::format("{}{} {:.3g} s", t.empty() ? "" : ", ", p.name, p.seconds);
    return t;
  }());
  spdlog::info("costliest stages: {} (all stages: --log-level debug, or summary.json)", [&] {
    auto sorted = s.stage_times;
    std::sort(sorted.begin(), sorted.end(),
              [](const StageTime& a, const StageTime& b) { return a.seconds > b.seconds; });
    std::string t;
    for (std::size_t k = 0; k < std::min<std::size_t>(3, sorted.size()); ++k)
      t += fmt::format("{}{} {:.1f} %", k ? ", " : "", sorted[k].name,
                       100 * sorted[k].seconds / std::max(s.wall_seconds, 1e-12));
    return t;
  }());
  for (const auto& f : summary_figures_) {
    double value = NAN;
    try {
      value = f.value();
    } catch (...) {
      try {
        rethrow_run_error(scene_.file, f.path, "summary figure '" + f.name + "' of " + f.component);
      } catch (...) {
        fail(std::current_exception());
      }
    }
    s.component_figures.push_back({f.component, f.name, value});
    spdlog::info("{}: {} = {}", f.component, f.name, value);
  }

  if (options.write_output) {
    json j;
    j["scene"] = scene_.file;
    j["name"] = scene_.name;
    j["status"] = s.status;
    j["dimension"] = D;
    j["components"] = json::array();
    for (const auto& [name, lib] : component_libraries_)
      j["components"].push_back({{"name", name}, {"library", lib}});
    j["libraries"] = json::array();
    for (const auto& l : libraries_) j["libraries"].push_back(l->path);
    j["particles"] = {{"total", s.particles},
                      {"fluid", s.fluid_particles},
                      {"wall", s.particles - s.fluid_particles}};
    j["steps"] = s.steps;
    j["neighbour_list_builds"] = s.neighbour_list_builds;
    j["neighbours_per_particle"] = s.neighbours_per_particle;
    j["end_time"] = s.end_time;
    j["wall_time_s"] = s.wall_seconds;
    j["particle_steps_per_second"] = s.particle_steps_per_second;
    j["dt"] = {{"min", s.steps ? s.min_dt : 0.0}, {"max", s.max_dt}};
    j["mass"] = {{"start", s.mass_start}, {"end", s.mass_end}};
    j["energy"] = {{"start", s.energy_start}, {"end", s.energy_end}};
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(s.state_hash));
    j["state_hash"] = hash;
    j["peak_memory_mib"] = peak_memory_mib();
    j["constants"] = {{"spacing", constants_.spacing},
                      {"smoothing_length", constants_.smoothing_length},
                      {"support_radius", constants_.support_radius},
                      {"sound_speed", eos_->reference_sound_speed()},
                      {"density", constants_.density}};
    j["stage_times_s"] = json::object();
    for (const auto& st : s.stage_times) j["stage_times_s"][st.name] = st.seconds;
    j["phase_times_s"] = json::object();
    for (const auto& p : s.phase_times) j["phase_times_s"][p.name] = p.seconds;
    j["component_figures"] = json::object();
    for (const auto& f : s.component_figures) j["component_figures"][f.component][f.name] = f.value;
    std::ofstream f(fs::path(out) / "summary.json");
    f << j.dump(2) << '\n';
  }
  if (failure) std::rethrow_exception(failure);
  return s;
}

}  // namespace

std::unique_ptr<Simulation> Simulation::create(const Scene& scene, const PluginCatalog& catalog) {
  if (scene.dimension == 2) return std::make_unique<SimulationImpl<2>>(scene, catalog);
  return std::make_unique<SimulationImpl<3>>(scene, catalog);
}

}  // namespace flumen
