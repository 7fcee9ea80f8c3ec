// The run: scene validation, plugin wiring, the plan of stages, the time loop and output.
#include "flumen/simulation.hpp"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <tbb/parallel_reduce.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "component_blocks.hpp"
#include "flumen/cell_linked_list.hpp"
#include "flumen/error.hpp"
#include "flumen/parallel.hpp"
#include "geometry.hpp"
#include "particle_state.hpp"
#include "plugin_errors.hpp"
#include "run_report.hpp"
#include "scene_constants.hpp"
#include "simulation_impl.hpp"
#include "stage_planner.hpp"
#include "vtk_writer.hpp"

namespace flumen {

using nlohmann::json;

namespace {

// Bytes of physical memory available now (MemAvailable of /proc/meminfo; all of it
// where that cannot be read).
double available_memory() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kib = 0;
  while (f >> key >> kib) {
    if (key == "MemAvailable:") return kib * 1024;
    f.ignore(256, '\n');
  }
  return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
}

// Refuses a scene whose estimated particles exceed the limit (the default: what the
// available memory holds), before any particle is made.
void check_particle_estimate(const std::string& file, double estimate, double max_particles,
                             int dimension) {
  const double per = dimension == 2 ? kBytesPerParticle2D : kBytesPerParticle3D;
  const bool by_memory = !(max_particles > 0);
  const double limit = by_memory ? available_memory() / per : max_particles;
  if (estimate <= limit) return;
  std::ostringstream os;
  os.precision(3);
  os << "the geometry makes about " << estimate << " particles (" << estimate * per / 1e9
     << " GB at " << per << " B each), more than ";
  if (by_memory)
    os << "the " << limit << " that the available memory (" << available_memory() / 1e9
       << " GB) holds";
  else
    os << "--max-particles " << limit;
  os << "; coarsen discretisation.spacing or raise the limit with --max-particles N";
  throw InputError(scene_error(file, "/discretisation/spacing", os.str()));
}

}  // namespace

template <int D>
class SimulationImpl<D>::Setup final : public SetupContext<D> {
 public:
  Setup(SimulationImpl& sim, std::string name, std::string instance, std::string path,
        std::string kind, int rank)
      : sim_(sim),
        name_(std::move(name)),
        instance_(std::move(instance)),
        path_(std::move(path)),
        kind_(std::move(kind)),
        rank_(rank) {}
  ParticleStore<D>& particles() override { return sim_.particles_; }
  const SceneConstants& constants() const override { return sim_.constants_; }
  const Kernel& kernel() const override { return *sim_.kernel_; }
  const EquationOfState& eos() const override { return *sim_.eos_; }
  const std::string& component_name() const override { return name_; }
  const std::string& instance_name() const override { return instance_; }
  std::string instance_field(const std::string& base) const override {
    return instance_.empty() ? base : base + "." + instance_;
  }
  std::string scene_path(const std::string& file) const override {
    const std::filesystem::path p(file);
    if (p.is_absolute()) return file;
    return (std::filesystem::path(sim_.scene_.file).parent_path() / p).string();
  }
  std::uint32_t object_index(const std::string& name) const override {
    for (std::size_t k = 0; k < sim_.object_names_.size(); ++k)
      if (sim_.object_names_[k] == name) return static_cast<std::uint32_t>(k);
    std::string known;
    for (const auto& n : sim_.object_names_) known += (known.empty() ? "" : ", ") + n;
    throw InputError("no geometry object is named '" + name + "'; objects: " + known);
  }
  const std::string& object_phase(std::uint32_t group) const override {
    return sim_.object_phases_.at(group);
  }
  void claim_wall_state() override {
    if (sim_.wall_state_claimed_)
      throw InputError(name_ + " and " + sim_.wall_state_owner_ +
                       " both set the wall pressure: name one wall method");
    sim_.wall_state_claimed_ = true;
    sim_.wall_state_owner_ = name_;
  }
  void declare_walls(const WallTreatment& walls) override {
    if (kind_ != "boundary")
      throw InputError("only a boundary component declares how the walls act; " + name_ + " is a " +
                       kind_ + " component");
    if (!sim_.walls_owner_.empty())
      throw InputError(name_ + " and " + sim_.walls_owner_ +
                       " are both wall methods: name one boundary component");
    sim_.walls_ = walls;
    sim_.walls_owner_ = name_;
  }
  const WallTreatment& walls() const override { return sim_.walls_; }
  std::span<const ObjectState<D>> objects() const override { return sim_.objects_; }
  const std::vector<WallSurface<D>>& wall_surfaces() const override { return sim_.wall_surfaces_; }
  StageBuilder<D> add_stage(StageInfo info) override {
    return sim_.new_stage(std::move(info), name_, path_, rank_);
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
        throw InputError("/name: two probes write probes/" + probe +
                         ".csv; give each its own \"name\"");
    sim_.probe_outputs_.emplace_back(probe, std::move(columns));
    return static_cast<int>(sim_.probe_outputs_.size()) - 1;
  }
  void add_summary_figure(const std::string& name, std::function<double()> value) override {
    sim_.summary_figures_.push_back({name_, name, path_, std::move(value)});
  }
  void add_integrand(Integrand integrand) override {
    if (!integrand.save || !integrand.restore || !integrand.drift || !integrand.kick)
      throw InputError(name_ + " adds an integrand without save, restore, drift and kick");
    sim_.integrands_.push_back(std::move(integrand));
  }
  VectorField request_fluid_force(std::uint32_t object) override {
    auto& r = sim_.fluid_force_;
    if (sim_.force_stages_set_up_)
      throw InputError(name_ +
                       " asks for the fluid force on the wall particles after the "
                       "force stages were set up; only a rigid_body component may");
    if (!r.active) {
      r.field = sim_.particles_.add_vector("fluid_force", "core");
      r.active = true;
      sim_.object_loads_.assign(sim_.objects_.size(), ObjectLoad{});
      r.object_loads = &sim_.object_loads_;
      sim_.fluid_force_owner_ = name_;
    }
    if (object >= sim_.object_loads_.size())
      throw InputError(name_ + " asks for the fluid force on object " + std::to_string(object) +
                       ", which the scene does not have");
    if (std::find(r.objects.begin(), r.objects.end(), object) == r.objects.end())
      r.objects.push_back(object);
    return r.field;
  }
  const FluidForceRequest& fluid_force() const override { return sim_.fluid_force_; }
  void add_fluid_force_writer() override { sim_.fluid_force_.writers.push_back(name_); }

 private:
  SimulationImpl& sim_;
  std::string name_, instance_, path_, kind_;
  int rank_;
};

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
  component_libraries_.emplace_back(c.label(), lib->path);
  return *lib->registry.find(c.name);
}

template <int D>
SimulationImpl<D>::SimulationImpl(const Scene& scene, const PluginCatalog& catalog,
                                  const CreateOptions& options)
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
  const Parameters domain = section("domain", domain_schema(), {"open"});
  const Parameters output = section("output", output_schema(), {"fields"});
  const Parameters run = section("run", run_schema());
  const auto geometry = parse_geometry(scene_);
  for (const auto& o : geometry) {
    object_names_.push_back(o.name);
    object_phases_.push_back(o.fluid ? o.params.string("phase") : std::string());
  }

  // Every component block is validated against its manifest schema before any
  // library is loaded.
  const ResolvedComponent kernel_c =
      resolve_component(scene_, r.at("kernel"), "/kernel", "kernel", catalog);
  const ResolvedComponent eos_c = resolve_component(scene_, r.at("eos"), "/eos", "eos", catalog);
  const ResolvedComponent integ_c =
      resolve_component(scene_, r.at("integrator"), "/integrator", "integrator", catalog);
  std::vector<ResolvedComponent> others;
  if (r.contains("components"))
    for (std::size_t k = 0; k < r.at("components").size(); ++k)
      others.push_back(resolve_component(scene_, r.at("components")[k],
                                         "/components/" + std::to_string(k), "", catalog));
  if (r.contains("probes"))
    for (std::size_t k = 0; k < r.at("probes").size(); ++k)
      others.push_back(resolve_component(scene_, r.at("probes")[k], "/probes/" + std::to_string(k),
                                         "probe", catalog));
  others.erase(std::remove_if(others.begin(), others.end(),
                              [](const ResolvedComponent& c) { return !c.enabled; }),
               others.end());
  for (std::size_t a = 0; a < others.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (others[a].label() == others[b].label() && others[a].entry->info.kind != "probe")
        throw InputError(
            scene_error(file, others[a].path + (others[a].instance.empty() ? "/type" : "/name"),
                        "'" + others[a].label() + "' is already named at " + others[b].path +
                            "; give each instance its own \"name\""));

  constants_ = read_scene_constants<D>(file, fluid, disc, fluid_height(geometry, D));
  DomainBox<D> box = read_domain<D>(file, domain);
  read_open_faces<D>(file, r.at("domain"), box);
  domain_lo_ = box.lo;
  domain_hi_ = box.hi;
  open_faces_ = box.open;
  if (std::find(open_faces_.begin(), open_faces_.end(), true) != open_faces_.end()) {
    // The outflow count: a probe row at every step that removes particles.
    std::vector<std::string> columns;
    for (int f = 0; f < 2 * D; ++f)
      if (open_faces_[f]) columns.push_back("removed_" + face_name(f, D).substr(0, 5));
    columns.push_back("removed_total");
    outflow_probe_ = static_cast<int>(probe_outputs_.size());
    probe_outputs_.emplace_back("outflow", columns);
  }
  constants_.period = box.period;
  for (int k = 0; k < D; ++k)
    constants_.domain_min[k] = box.lo[k], constants_.domain_max[k] = box.hi[k];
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
  check_particle_estimate(file, estimate_particle_count(geometry, constants_.spacing, D, layers),
                          options.max_particles, D);
  build_particles<D>(geometry, constants_, *eos_, layers, particles_);
  wall_surfaces_ = build_wall_surfaces<D>(geometry, constants_.spacing);
  initialise_objects();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    for (int k = 0; k < D; ++k)
      if (particles_.position()[i][k] < domain_lo_[k] ||
          particles_.position()[i][k] > domain_hi_[k] ||
          (constants_.period[k] > 0 && particles_.position()[i][k] >= domain_hi_[k]))
        throw InputError(scene_error(file, "/domain",
                                     "particle at " + format_vec<D>(particles_.position()[i]) +
                                         " lies outside the domain; enlarge it"));
  skin_ = disc.number("neighbour_skin") * constants_.smoothing_length;
  // What the list computes its kernel values with (set here too, so that a list restored
  // from a checkpoint has them before its first renewal).
  neighbours_.computed_kernel_values = disc.string("kernel_values") == "computed";
  neighbours_.kernel = kernel_.get();
  neighbours_.h = constants_.smoothing_length;
  neighbours_.dimension = D;
  try {
    cells_.configure(domain_lo_, domain_hi_, constants_.support_radius + skin_, constants_.period);
  } catch (const InputError& e) {
    throw InputError(scene_error(file, "/domain", e.what()));
  }

  // Core stage: reset of the rates to gravity for fluid particles (rates phase); the
  // equation-of-state stage is added after the components (it skips walls whose
  // state a boundary component sets).
  {
    auto st = new_stage({.name = "reset_rates", .phase = Phase::rates}, "core", "", -2);
    const auto kind = st.reads(field::kind);
    const auto a = st.writes(field::acceleration, kFluid);
    const auto d = st.writes(field::density_rate);
    st.run([this, kind, a, d](StepContext<D>& c) {
      const auto k = c[kind];
      const auto acc = c[a];
      const auto rate = c[d];
      const Vec<D> g = constants_.gravity_vector<D>();
      for_each_particle(c.size(), [&](std::size_t i) {
        if (k[i] == kFluid) acc[i] = g;
        rate[i] = 0;
      });
    });
  }

  auto make = [&](const ResolvedComponent& c, int rank) {
    const RegistryEntry& e = load(c, catalog);
    Setup setup(*this, c.label(), c.instance, c.path, c.entry->info.kind, rank);
    try {
      if constexpr (D == 2)
        components_.push_back(e.make_2d(c.params));
      else
        components_.push_back(e.make_3d(c.params));
      component_labels_.push_back(c.label());
      components_.back()->setup(setup);
    } catch (...) {
      rethrow_setup_error(file, c.path, c.name);
    }
  };
  // A sediment phase is moved by its own component (its rheology, its rigid regime);
  // without one it would be a heavy fluid, which nobody asked for.
  for (const auto& o : geometry)
    if (o.sediment && std::none_of(others.begin(), others.end(), [](const ResolvedComponent& c) {
          return c.entry->info.kind == "sediment";
        }))
      throw InputError(scene_error(
          file, o.path + "/phase",
          "'" + o.name +
              "' is a sediment, which needs a component of kind sediment to move it "
              "(sediment.mohr_coulomb, docs/physics/sediment.md); add one to /components or "
              "make the object water"));
  make(integ_c, -1);
  if (!integrator_)
    throw InputError(
        scene_error(file, "/integrator", integ_c.name + " did not provide an integrator"));
  // The boundary components first: they declare how the walls act, which the fluid,
  // viscosity and correction components ask in their setup(). Stages are then planned in
  // the scene's order of components (their rank), whatever the order of setup.
  // Before them the rigid bodies: they ask the wall method and the force stages for the
  // fluid force on their walls.
  auto early = [](const std::string& kind) { return kind == "boundary" || kind == "rigid_body"; };
  for (std::size_t k = 0; k < others.size(); ++k)
    if (others[k].entry->info.kind == "rigid_body") make(others[k], static_cast<int>(k));
  force_stages_set_up_ = true;
  for (std::size_t k = 0; k < others.size(); ++k)
    if (others[k].entry->info.kind == "boundary") make(others[k], static_cast<int>(k));
  for (std::size_t k = 0; k < others.size(); ++k)
    if (!early(others[k].entry->info.kind)) make(others[k], static_cast<int>(k));
  if (fluid_force_.active) {
    if (!walls_.particles_in_sums && !walls_.writes_fluid_force)
      throw InputError(scene_error(
          file, "/components",
          fluid_force_owner_ + " needs the fluid force on its wall particles, which " +
              walls_owner_ +
              " does not give (it keeps wall particles out of the sums and sums its own wall "
              "terms without their reaction)"));
    if (fluid_force_.writers.empty())
      throw InputError(scene_error(file, "/components",
                                   fluid_force_owner_ +
                                       " needs the fluid force on its wall particles, and no "
                                       "component of the scene writes it: use fluid.wcsph"));
    // Zeroed at the start of the rates phase; the force stages add their shares.
    auto st = new_stage({.name = "reset_fluid_force", .phase = Phase::rates}, "core", "", -2);
    const auto kind = st.reads(field::kind);
    const auto load = st.writes(fluid_force_.field, kWall);
    st.run([this, kind, load](StepContext<D>& c) {
      const auto k = c[kind];
      const auto f = c[load];
      for_each_particle(c.size(), [&](std::size_t i) {
        if (k[i] != kFluid) f[i].setZero();
      });
      std::fill(object_loads_.begin(), object_loads_.end(), ObjectLoad{});
    });
  }
  add_object_placement();
  const bool fluid_only = wall_state_claimed_;
  {
    auto st = new_stage({.name = "equation_of_state", .phase = Phase::state}, eos_c.name,
                        eos_c.path, static_cast<int>(others.size()));
    const std::uint8_t only = fluid_only ? kFluid : kAnyKind;
    const auto density = st.reads(field::density, only);
    const auto kind = st.reads(field::kind);
    const auto pressure = st.writes(field::pressure, only);
    if (particles_.provided(kRestDensityField)) {
      // Phases of several rest densities rho_k share the equation of state with one c0
      // (docs/physics/sediment.md 8.1): p = (rho_k/rho0) p_EOS(rho rho0/rho_k), which for
      // Tait is B_k ((rho/rho_k)^gamma - 1) with B_k = rho_k c0^2/gamma.
      const auto rest = st.reads(particles_.find_scalar(kRestDensityField));
      const double rho0 = constants_.density;
      st.run([fluid_only, density, kind, pressure, rest, rho0](StepContext<D>& c) {
        const auto rho = c[density];
        const auto p = c[pressure];
        const auto k = c[kind];
        const auto r0 = c[rest];
        for_each_particle(rho.size(), [&](std::size_t i) {
          if (fluid_only && k[i] != kFluid) return;
          p[i] = r0[i] / rho0 * c.eos.pressure_of(rho[i] * rho0 / r0[i]);
        });
      });
    } else {
      st.run([fluid_only, density, kind, pressure](StepContext<D>& c) {
        const auto rho = c[density];
        const auto p = c[pressure];
        const auto k = c[kind];
        for_each_block(rho.size(), [&](std::size_t b, std::size_t e) {
          if (!fluid_only) {
            c.eos.pressure(rho.subspan(b, e - b), p.subspan(b, e - b));
            return;
          }
          for (std::size_t i = b; i < e; ++i)  // runs of fluid particles
            if (k[i] == kFluid) {
              std::size_t j = i;
              while (j < e && k[j] == kFluid) ++j;
              c.eos.pressure(rho.subspan(i, j - i), p.subspan(i, j - i));
              i = j;
            }
        });
      });
    }
  }
  choose_frame_fields();
  order_stages();
}

template <int D>
StageBuilder<D> SimulationImpl<D>::new_stage(StageInfo info, const std::string& component,
                                             const std::string& path, int rank) {
  Stage<D> stage;
  stage.name = std::move(info.name);
  stage.phase = info.phase;
  stages_.push_back({std::move(stage), component, 0.0, path, rank});
  return StageBuilder<D>(stages_.back().stage, particles_, &object_names_);
}

template <int D>
void SimulationImpl<D>::order_stages() {
  for (const auto& s : stages_)
    if (!s.stage.run)
      throw InputError(scene_error(scene_.file, s.path.empty() ? "/" : s.path,
                                   "stage '" + s.stage.name + "' of " + s.component +
                                       " was declared without a body (StageBuilder::run)"));
  std::stable_sort(stages_.begin(), stages_.end(),
                   [](const StageEntry& a, const StageEntry& b) { return a.rank < b.rank; });
  std::vector<StageDeclaration> declared;
  for (const auto& s : stages_)
    declared.push_back({s.stage.name, s.component, s.stage.phase, s.stage.reads, s.stage.writes,
                        s.stage.accumulates});
  std::vector<std::size_t> order;
  try {
    order = plan_stage_order(
        declared, [&](const std::string& f) { return f == "objects" || particles_.provided(f); });
  } catch (const InputError& e) {
    throw InputError(scene_error(scene_.file, "/components", e.what()));
  }
  std::deque<StageEntry> ordered;
  for (std::size_t k : order) ordered.push_back(std::move(stages_[k]));
  stages_ = std::move(ordered);
  for (auto& v : phase_stages_) v.clear();
  for (std::size_t k = 0; k < stages_.size(); ++k)
    phase_stages_[static_cast<int>(stages_[k].stage.phase)].push_back(k);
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
  p.probes = probe_outputs_;
  for (const auto& f : summary_figures_) p.summary_figures.emplace_back(f.component, f.name);
  for (std::size_t i = 0; i < particles_.size(); ++i)
    (particles_.kind()[i] == kFluid ? p.fluid_particles : p.wall_particles)++;
  p.smoothing_length = constants_.smoothing_length;
  p.support_radius = constants_.support_radius;
  p.sound_speed = eos_->reference_sound_speed();
  p.walls_owner = walls_owner_;
  p.wall_particles_in_sums = walls_.particles_in_sums;
  p.viscous_wall_particles = walls_.viscous_wall_particles;
  return p;
}

template class SimulationImpl<2>;
template class SimulationImpl<3>;

std::unique_ptr<Simulation> Simulation::create(const Scene& scene, const PluginCatalog& catalog,
                                               const CreateOptions& options) {
  if (scene.dimension == 2) return std::make_unique<SimulationImpl<2>>(scene, catalog, options);
  return std::make_unique<SimulationImpl<3>>(scene, catalog, options);
}

}  // namespace flumen
