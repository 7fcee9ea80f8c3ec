// What a component contributes to a run: fields, stages in fixed phases, time-step limits.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "flumen/cell_linked_list.hpp"
#include "flumen/component_state.hpp"
#include "flumen/equation_of_state.hpp"
#include "flumen/kernel.hpp"
#include "flumen/neighbour_list.hpp"
#include "flumen/object_state.hpp"
#include "flumen/particle_store.hpp"
#include "flumen/types.hpp"
#include "flumen/wall_surface.hpp"

namespace flumen {

// The fixed phases of one rate evaluation and of one step, in execution order.
// boundary_motion .. coupling run each time the integrator evaluates rates;
// post_step and observe run once per step after the integrator.
enum class Phase { boundary_motion, state, rates, coupling, post_step, observe };
inline constexpr int kPhaseCount = 6;
const char* to_string(Phase phase);

template <int D>
class StepContext;

// The columns every particle has besides the registered fields.
struct KindColumn {};   // ParticleKind as a byte: kFluid, kWall
struct IdColumn {};     // fixed number of the particle for the whole run
struct GroupColumn {};  // index of the geometry object it came from
// The rigid state of every geometry object (ObjectState, indexed by group), and of one.
struct ObjectTable {};
struct ObjectEntry {
  std::uint32_t group = 0;
};

// The core's own fields and columns, as a stage declares them: stage.reads(field::position).
namespace field {
inline constexpr VectorField position{0}, velocity{1}, acceleration{2};
inline constexpr ScalarField density{0}, pressure{1}, mass{2}, density_rate{3};
inline constexpr KindColumn kind{};
inline constexpr IdColumn id{};
inline constexpr GroupColumn group{};
}  // namespace field

// What a stage may do with a field, as its declaration returned it; inside the stage,
// c[handle] is the field's span: read-only for a Reading, writable for a Writing.
template <class Field>
struct Reading {
  Field field;
};
template <class Field>
struct Writing {
  Field field;
};

// Which rates an evaluation is for. A staggered integrator (SPHinXsys's acoustic step,
// docs/physics/integration.md 3.3) asks for the acceleration, moves the velocity, then
// asks for the density rate: a stage may then skip the terms that are not wanted
// (fluid.wcsph does); computing them anyway is correct, only slower.
enum class RateTerms { all, acceleration, density_rate };

// No restriction to a kind of particle (see StageBuilder).
inline constexpr std::uint8_t kAnyKind = 0xff;

// A stage as the core keeps it: the fields it declared (by name; "pressure@wall" is the
// wall particles' part of "pressure") and its body. Built by a StageBuilder.
template <int D>
struct Stage {
  std::string name;
  Phase phase = Phase::rates;
  std::vector<std::string> reads, writes, accumulates;
  std::function<void(StepContext<D>&)> run;
};

// The name and phase of a new stage: s.add_stage({.name = "continuity", .phase = Phase::rates}).
struct StageInfo {
  std::string name;
  Phase phase = Phase::rates;
};

// Declares what a stage does with each field; each declaration returns the handle through
// which the stage reaches the field, so a stage touches only what it declared. Within a
// phase the core runs, per field, plain writers first, then stages that update it or
// accumulate into it (several may), then readers; two plain writers of overlapping
// fields in one phase are an error. `only` restricts a declaration to the particles of
// one kind (kFluid or kWall): writers of the fluid part and of the wall part of a field
// then do not conflict.
template <int D>
class StageBuilder {
 public:
  StageBuilder(Stage<D>& stage, ParticleStore<D>& particles,
               const std::vector<std::string>* object_names = nullptr)
      : stage_(&stage), particles_(&particles), object_names_(object_names) {}

  template <class Field>
  Reading<Field> reads(Field f, std::uint8_t only = kAnyKind) {
    stage_->reads.push_back(name_of(f, only));
    return {f};
  }
  // A plain write: the stage sets the field (or its part) without reading it.
  template <class Field>
  Writing<Field> writes(Field f, std::uint8_t only = kAnyKind) {
    static_assert(std::is_same_v<Field, ScalarField> || std::is_same_v<Field, VectorField>,
                  "kind, id and group are the core's: a stage may only read them");
    stage_->writes.push_back(name_of(f, only));
    return {f};
  }
  // Reads and writes the field: after its plain writers, before its readers.
  template <class Field>
  Writing<Field> updates(Field f, std::uint8_t only = kAnyKind) {
    reads(f, only);
    return writes(f, only);
  }
  // Adds into the field (f[i] += ...): after its plain writers, before its readers.
  template <class Field>
  Writing<Field> accumulates(Field f, std::uint8_t only = kAnyKind) {
    static_assert(std::is_same_v<Field, ScalarField> || std::is_same_v<Field, VectorField>,
                  "kind, id and group are the core's: a stage may only read them");
    stage_->accumulates.push_back(name_of(f, only));
    return {f};
  }
  // A read of a vector field that another component registers, by name (that component
  // may be set up before or after this one). If no named component provides it, the plan
  // is refused with the field's name.
  Reading<VectorField> reads_vector(const std::string& name, std::uint8_t only = kAnyKind) {
    stage_->reads.push_back(name + suffix(only));
    return {particles_->add_vector(name, "")};
  }
  // A read of every object's rigid state: c[handle][group] is its ObjectState.
  Reading<ObjectTable> reads_objects() {
    stage_->reads.push_back("objects");
    return {};
  }
  // This stage sets the rigid state of object `group` (SetupContext::object_index) in
  // every call; the core then places the object's wall particles by it before the
  // boundary_motion phase ends. One stage per object writes it.
  Writing<ObjectEntry> writes_object(std::uint32_t group) {
    const bool named = object_names_ && group < object_names_->size();
    stage_->writes.push_back("objects@" +
                             (named ? (*object_names_)[group] : std::to_string(group)));
    return {{group}};
  }
  // The stage's body, run once per phase call.
  void run(std::function<void(StepContext<D>&)> body) { stage_->run = std::move(body); }

 private:
  static std::string suffix(std::uint8_t only) {
    return only == kAnyKind ? "" : only == kFluid ? "@fluid" : "@wall";
  }
  std::string name_of(ScalarField f, std::uint8_t only) const {
    return particles_->scalar_name(f) + suffix(only);
  }
  std::string name_of(VectorField f, std::uint8_t only) const {
    return particles_->vector_name(f) + suffix(only);
  }
  static std::string name_of(KindColumn, std::uint8_t) { return "kind"; }
  static std::string name_of(IdColumn, std::uint8_t) { return "id"; }
  static std::string name_of(GroupColumn, std::uint8_t) { return "group"; }
  Stage<D>* stage_;
  ParticleStore<D>* particles_;
  const std::vector<std::string>* object_names_;
};

// Everything a stage sees while it runs: the fields it declared (c[handle]; spans are
// valid for this call only), the neighbours, the scene's constants, the clock.
template <int D>
class StepContext {
 public:
  StepContext(ParticleStore<D>& particles, const NeighbourList& neighbours,
              const CellLinkedList<D>& cells, const SceneConstants& constants, const Kernel& kernel,
              const EquationOfState& eos, double time, double dt, long step,
              std::span<ObjectState<D>> objects = {})
      : neighbours(neighbours),
        cells(cells),
        constants(constants),
        kernel(kernel),
        eos(eos),
        time(time),
        dt(dt),
        step(step),
        particles_(particles),
        objects_(objects) {}

  std::size_t size() const { return particles_.size(); }
  std::span<const Vec<D>> operator[](Reading<VectorField> h) const {
    return std::as_const(particles_).vector(h.field);
  }
  std::span<Vec<D>> operator[](Writing<VectorField> h) const { return particles_.vector(h.field); }
  std::span<const double> operator[](Reading<ScalarField> h) const {
    return std::as_const(particles_).scalar(h.field);
  }
  std::span<double> operator[](Writing<ScalarField> h) const { return particles_.scalar(h.field); }
  std::span<const std::uint8_t> operator[](Reading<KindColumn>) const {
    return std::as_const(particles_).kind();
  }
  std::span<const std::uint64_t> operator[](Reading<IdColumn>) const {
    return std::as_const(particles_).id();
  }
  std::span<const std::uint32_t> operator[](Reading<GroupColumn>) const {
    return std::as_const(particles_).group();
  }
  std::span<const ObjectState<D>> operator[](Reading<ObjectTable>) const { return objects_; }
  ObjectState<D>& operator[](Writing<ObjectEntry> h) const { return objects_[h.field.group]; }

  const NeighbourList& neighbours;
  // The bins of the last neighbour-list build: for_each_candidate(p) yields every
  // particle within the kernel support of any point p (and more), for point queries.
  const CellLinkedList<D>& cells;
  const SceneConstants& constants;
  const Kernel& kernel;
  const EquationOfState& eos;
  double time = 0;  // time of the state being evaluated (s)
  double dt = 0;    // current step (s)
  long step = 0;
  RateTerms terms = RateTerms::all;  // which rates the integrator will use
  // Writes one row to a probe file opened with SetupContext::add_probe_output.
  std::function<void(int probe, std::span<const double> values)> write_probe;

 private:
  ParticleStore<D>& particles_;
  std::span<ObjectState<D>> objects_;
};

// How the walls of a scene act in the fluid's equations: one decision, declared by the
// scene's boundary component (SetupContext::declare_walls) and asked by every stage that
// sums over neighbours (SetupContext::walls). Without a boundary component: the default.
struct WallTreatment {
  // Wall particles enter the fluid's SPH sums (continuity, momentum, the gradient
  // correction) as neighbours: the particle methods (dummy, dynamic walls). The other
  // methods keep them out and add wall terms of their own.
  bool particles_in_sums = true;
  // Viscous terms (artificial, laminar) act between fluid and wall particles at the
  // wall's velocity (no-slip); false: they skip wall particles (free-slip through the
  // particles; a surface method may add its own wall friction).
  bool viscous_wall_particles = true;
  // A method that keeps wall particles out of the sums but gives the reaction of its own
  // wall force when a rigid body asks (FluidForceRequest): on the wall particles (the
  // repulsive walls) or as a resultant per object (the ghost and semi-analytic walls).
  // Rigid bodies work with it; without it they are refused.
  bool writes_fluid_force = false;
};

// Degrees of freedom besides the particles that the integrator advances with the same
// drifts and kicks as the fluid, so that the coupling keeps the integrator's order (a
// rigid body's pose and velocity, docs/physics/coupling.md 7.2). `drift(dt)` moves the
// positions by dt times the velocities, `kick(dt)` the velocities by dt times the
// accelerations of the last rate evaluation that computed forces; `save` keeps the state
// of the step's start and `restore` returns to it.
struct Integrand {
  std::function<void()> save, restore;
  std::function<void(double dt)> drift, kick;
};

// The resultant of the fluid's force on one wall object in one rate evaluation: force (N;
// N per metre of span in 2D) and torque about the origin of the coordinates (N m; in 2D
// only z), gravity not included.
struct ObjectLoad {
  double force[3] = {0, 0, 0};
  double torque[3] = {0, 0, 0};
};

// The force of the fluid on the rigid bodies, asked for by them
// (docs/physics/coupling.md 7.1). `field` holds, on each wall particle, the sum over its fluid
// neighbours of the exact reaction of the pair terms those fluid particles feel from it (the
// particle wall methods, and repulsive walls). A wall method with no per-particle wall force (ghost
// and semi-analytic walls) adds the resultant on each object in `objects` to `object_loads`
// (indexed by the object's group) instead. The core sets both to zero at the start of
// the rates phase; each force stage adds its share (declaring accumulates(field, kWall)
// for its place in the order, writing object_loads only after its parallel loop, in
// particle order) and names itself in `writers`. A body's load is the sum of its particles'
// field and its object load. Without a request (`active` false) nothing is computed.
struct FluidForceRequest {
  bool active = false;
  VectorField field{};
  std::vector<std::string> writers;
  std::vector<std::uint32_t> objects;               // groups of the objects whose load is asked
  std::vector<ObjectLoad>* object_loads = nullptr;  // by group; owned by the core
};

// What the integrator drives: rate evaluations and the time step.
template <int D>
struct IntegratorContext {
  ParticleStore<D>& particles;
  const SceneConstants& constants;
  double time = 0;
  long step = 0;
  std::function<void(double time)> evaluate_rates;  // runs boundary_motion .. coupling
  // The same, with keep_neighbours: the neighbour pairs, kernel values and x_ij of the
  // last renewal kept (the acoustic sub-steps of dual time stepping, Zhang, Rezavand & Hu
  // 2020; the integrator bounds how far particles move meanwhile), and `terms`: which
  // rates will be used (StepContext::terms).
  std::function<void(double time, bool keep_neighbours, RateTerms terms)> evaluate_rates_as;
  std::function<double()> time_step;  // after evaluate_rates: the allowed dt
  // The scene's other degrees of freedom (rigid bodies); an integrator applies to them
  // the drifts and kicks it applies to the fluid particles' positions and velocities.
  std::vector<Integrand>* integrands = nullptr;
  void save_integrands() const {
    each([](Integrand& b) { b.save(); });
  }
  void restore_integrands() const {
    each([](Integrand& b) { b.restore(); });
  }
  void drift_integrands(double dt) const {
    each([dt](Integrand& b) { b.drift(dt); });
  }
  void kick_integrands(double dt) const {
    each([dt](Integrand& b) { b.kick(dt); });
  }

 private:
  template <class F>
  void each(F f) const {
    if (integrands)
      for (auto& b : *integrands) f(b);
  }
};

template <int D>
using IntegratorFunction = std::function<double(IntegratorContext<D>&)>;  // returns dt taken

// A time-step limit (s) computed from the current rates; the core takes the minimum.
template <int D>
using TimeStepLimit = std::function<double(const ParticleStore<D>&)>;

// Given to Component::setup: register fields, add stages, a limit or the integrator.
template <int D>
class SetupContext {
 public:
  virtual ~SetupContext() = default;
  virtual ParticleStore<D>& particles() = 0;
  virtual const SceneConstants& constants() const = 0;
  virtual const Kernel& kernel() const = 0;
  virtual const EquationOfState& eos() const = 0;
  // "<type>" or, for an instance with a "name", "<type>[<name>]": use it as the owner
  // of fields and in messages.
  virtual const std::string& component_name() const = 0;
  // The block's "name" ("" when it gives none). Several instances of one component may
  // share a scene only with names; give the fields one registers per instance with
  // instance_field(base), "<base>.<name>" (just "<base>" without a name).
  virtual const std::string& instance_name() const = 0;
  virtual std::string instance_field(const std::string& base) const = 0;
  // A file the scene names (a parameter's value): relative paths are taken from the scene
  // file's folder, absolute ones as they are.
  virtual std::string scene_path(const std::string& file) const = 0;
  // Index of the named geometry object (the `group` of its particles); throws an
  // InputError listing the names when there is none.
  virtual std::uint32_t object_index(const std::string& name) const = 0;
  // The "phase" of geometry object `group`: "water" or "sediment" for a fluid object,
  // "" for a wall. A scene with fluid objects of several rest densities has the scalar
  // field "rest_density" (rho_k, kg/m^3; the core's), and particles of mass rho_k dp^d.
  virtual const std::string& object_phase(std::uint32_t group) const = 0;
  // Declares that this component sets the density and pressure of wall particles:
  // the core's equation-of-state stage then covers fluid particles only.
  virtual void claim_wall_state() = 0;
  // The boundary component declares how the walls act (once per scene; components of
  // kind "boundary" are set up before all others, so every other setup() sees it).
  virtual void declare_walls(const WallTreatment& walls) = 0;
  virtual const WallTreatment& walls() const = 0;
  // The rigid state of every geometry object at t = 0, by group (ObjectState): its
  // centroid0; a stage reads the state as it is now with StageBuilder::reads_objects().
  virtual std::span<const ObjectState<D>> objects() const = 0;
  // The fluid-side surfaces of the wall objects at t = 0, as elements of about dp.
  virtual const std::vector<WallSurface<D>>& wall_surfaces() const = 0;
  // A new stage of this component: declare its fields on the returned builder, then
  // give it its body with run(). The builder stays valid until setup() returns.
  virtual StageBuilder<D> add_stage(StageInfo info) = 0;
  virtual void add_time_step_limit(std::string name, TimeStepLimit<D> limit) = 0;
  virtual void set_integrator(IntegratorFunction<D> integrator) = 0;
  // Opens probes/<name>.csv with a header "t,<columns>"; returns the probe index.
  virtual int add_probe_output(const std::string& name, std::vector<std::string> columns) = 0;
  // A figure of this component that the run prints at its end and writes into
  // summary.json under "component_figures"/<component>/<name> (e.g. a count of fallbacks).
  virtual void add_summary_figure(const std::string& name, std::function<double()> value) = 0;
  // Degrees of freedom that the integrator advances with the fluid (a rigid body's).
  virtual void add_integrand(Integrand integrand) = 0;
  // Asks the force stages for the fluid force on object `object` (FluidForceRequest) and
  // returns the field of the per-particle part. Components of kind "rigid_body" are set
  // up first, so that the boundary and the force stages see the request; a later request
  // is refused.
  virtual VectorField request_fluid_force(std::uint32_t object) = 0;
  // For a force stage: what is asked for (`active` false: nothing). A stage that
  // adds to it calls add_fluid_force_writer() and declares accumulates(request.field, kWall);
  // a stage that adds fluid-wall pair forces but cannot write their reaction refuses a
  // scene with an active request.
  virtual const FluidForceRequest& fluid_force() const = 0;
  virtual void add_fluid_force_writer() = 0;
};

// A plugin component of dimension D. It is constructed from validated parameters and
// wires itself into the run in setup(); it never writes a time loop.
template <int D>
class Component {
 public:
  virtual ~Component() = default;
  virtual void setup(SetupContext<D>& context) = 0;
  // Checkpoint and restart (docs/reliability.md): the state this component changes during
  // a run and reads later, beyond its particle fields (the core keeps every field). A
  // component with such state (a SampleClock, the time of its previous call, a counter)
  // must write all of it here and read it back in restore_state, or a resumed run differs
  // from one that was never stopped. restore_state runs after setup(); the defaults keep
  // nothing, which is right for a component whose members are fixed after setup().
  virtual void save_state(ComponentState& state) const { (void)state; }
  virtual void restore_state(const ComponentState& state) { (void)state; }
};

}  // namespace flumen
