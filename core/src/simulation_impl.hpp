// The run of a scene: the one class behind Simulation, private to the core. Its members
// are defined by purpose: construction, wiring and plan in simulation.cpp, the time loop
// in time_loop.cpp.
#pragma once

#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "component_blocks.hpp"
#include "flumen/cell_linked_list.hpp"
#include "flumen/component.hpp"
#include "flumen/registry.hpp"
#include "flumen/simulation.hpp"
#include "particle_state.hpp"
#include "vtk_writer.hpp"

namespace flumen {

template <int D>
class SimulationImpl final : public Simulation {
 public:
  SimulationImpl(const Scene& scene, const PluginCatalog& catalog, const CreateOptions& options);
  Plan plan() const override;
  RunSummary run(const RunOptions& options) override;
  void restore(const std::string& checkpoint_file) override;  // checkpoint.cpp
  std::uint64_t state_hash() const override { return flumen::state_hash(particles_); }
  ParticleSnapshot snapshot() const override { return particle_snapshot(particles_, time_); }

 private:
  struct StageEntry {
    Stage<D> stage;
    std::string component;
    double seconds = 0;
    std::string path;  // JSON pointer of the component's block ("" for the core)
    int rank = 0;      // the component's place in the scene: ties in the plan follow it
  };
  class Setup;

  const RegistryEntry& load(const ResolvedComponent& c, const PluginCatalog& catalog);
  // A new stage of `component` (at JSON pointer `path`), declared through the builder.
  StageBuilder<D> new_stage(StageInfo info, const std::string& component, const std::string& path,
                            int rank);
  void order_stages();
  // The objects' states at t = 0 (rigid_objects.cpp).
  void initialise_objects();
  // For the objects whose state a stage writes: the core stage that places their wall
  // particles by the state (rigid_objects.cpp).
  void add_object_placement();
  void choose_frame_fields();
  // Every field of the particle store beyond those a frame always holds.
  std::vector<FrameField> all_frame_fields() const;
  // OUT/failed_step.vtp: the state that failed the guard, with every field.
  void write_failed_step(const std::string& out) const;
  void report_start(const std::string& out, bool writes, long max_steps);
  // After the first step: its dt and the number of steps it suggests.
  void report_first_step() const;
  void run_phase(Phase phase, double time, RateTerms terms = RateTerms::all);
  void evaluate_rates(double time, bool frozen = false, RateTerms terms = RateTerms::all);
  void freeze_pair_geometry();
  // Brings positions along periodic axes back into [min, max).
  void wrap_periodic();
  double time_step_limit();
  // The guard after every step: non-finite state or fluid outside the domain.
  void guard() const {
    check_particles(particles_, {domain_lo_, domain_hi_, constants_.period, open_faces_}, when(),
                    dt_, constants_.smoothing_length);
  }
  // Removes the fluid particles that left through an open face and counts them
  // (time_loop.cpp); the neighbour list is then rebuilt.
  void remove_outflow();
  double total_mass() const { return fluid_mass(particles_); }
  double total_energy() const {
    return fluid_energy(particles_, constants_.gravity_vector<D>(), *eos_);
  }
  StepContext<D> step_context(double time);
  // The whole state of the run into `path`, atomically (checkpoint.cpp); probe files are
  // flushed first and their lengths kept, so that a resumed run continues them exactly.
  void write_checkpoint(const std::string& path, const std::string& invocation);
  // FNV-1a of the resolved scene JSON: a checkpoint is of this scene only.
  std::uint64_t scene_hash() const;

  // Libraries first: destroyed after every object they created.
  std::vector<std::shared_ptr<LoadedLibrary>> libraries_;
  std::vector<std::pair<std::string, std::string>> component_libraries_;
  Scene scene_;
  SceneConstants constants_;
  std::unique_ptr<Kernel> kernel_;
  std::unique_ptr<EquationOfState> eos_;
  std::vector<std::unique_ptr<Component<D>>> components_;
  std::vector<std::string> component_labels_;  // of components_, for the checkpoint
  ParticleStore<D> particles_;
  CellLinkedList<D> cells_;
  NeighbourList neighbours_;
  std::deque<StageEntry> stages_;  // a deque: builders keep references while setting up
  std::array<std::vector<std::size_t>, kPhaseCount> phase_stages_;
  struct LimitEntry {
    std::string name, path;
    TimeStepLimit<D> limit;
  };
  std::vector<LimitEntry> limits_;
  // Per criterion (acoustic, speed, force, then limits_): how often it was the smallest.
  std::vector<long> limit_decisions_;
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
  std::vector<std::string> object_phases_;  // "water", "sediment"; "" for walls
  std::vector<ObjectState<D>> objects_;     // by group
  std::vector<WallSurface<D>> wall_surfaces_;
  bool wall_state_claimed_ = false;
  std::string wall_state_owner_;
  WallTreatment walls_;
  std::string walls_owner_;
  std::vector<Integrand> integrands_;  // rigid bodies' degrees of freedom
  FluidForceRequest fluid_force_;
  std::vector<ObjectLoad> object_loads_;  // fluid_force_.object_loads
  std::string fluid_force_owner_;         // the first component that asked for it
  bool force_stages_set_up_ = false;
  Vec<D> domain_lo_, domain_hi_;
  std::array<bool, 6> open_faces_{};
  std::array<long, 6> outflow_{};  // fluid particles removed through each face
  double outflow_mass_ = 0;
  int outflow_probe_ = -1;  // index of probes/outflow.csv (with an open face)
  std::vector<std::uint32_t> kept_;
  double end_time_ = 0, frame_interval_ = 0, progress_interval_ = 2;
  long max_steps_ = 0, reorder_interval_ = 1;
  bool write_probes_ = true;
  double time_ = 0, dt_ = 0, neighbour_seconds_ = 0;
  long step_ = 0;
  // Verlet list: positions at the last build, skin (m), and whether indices changed.
  std::vector<Vec<D>> reference_positions_;
  double skin_ = 0;
  bool list_stale_ = true;
  long list_builds_ = 0, evaluations_ = 0;
  // The run's course that outlives one call of run(): kept in checkpoints.
  long frame_count_ = 0;
  double next_frame_ = 0, next_checkpoint_ = 0;
  PvdCollection::Entries frames_written_;
  double mass_start_ = 0, energy_start_ = 0, min_dt_ = INFINITY, max_dt_ = 0;
  // Wall time of the run's earlier calls (a resumed run's summary counts all of them), and
  // the wall-clock start of this call's time loop.
  double wall_seconds_before_ = 0;
  std::chrono::steady_clock::time_point wall_start_{};
  bool resumed_ = false;
  // Bytes of each probe file at the checkpoint a run resumes (by probe name).
  std::vector<std::pair<std::string, std::uint64_t>> probe_bytes_;
  bool list_outdated() const;
};

}  // namespace flumen
