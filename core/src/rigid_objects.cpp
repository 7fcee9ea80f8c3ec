// The geometry objects as rigid bodies: their state at t = 0, and the core stage that
// places the wall particles of every object whose state a stage writes.
#include <Eigen/Geometry>

#include "flumen/error.hpp"
#include "flumen/parallel.hpp"
#include "simulation_impl.hpp"

namespace flumen {
namespace {

Eigen::Vector3d lift(const Vec<2>& r) {
  return {r.x(), r.y(), 0};
}
Eigen::Vector3d lift(const Vec<3>& r) {
  return r;
}
Eigen::Vector3d lift_angular(const AngularVec<2>& w) {
  return {0, 0, w[0]};
}
Eigen::Vector3d lift_angular(const AngularVec<3>& w) {
  return w;
}

}  // namespace

template <int D>
void SimulationImpl<D>::initialise_objects() {
  // centroid0: of the object's wall particles, or of all its particles when it has none.
  objects_.assign(object_names_.size(), ObjectState<D>{});
  std::vector<Vec<D>> sum_wall(objects_.size(), Vec<D>::Zero()),
      sum(objects_.size(), Vec<D>::Zero());
  std::vector<std::size_t> n_wall(objects_.size(), 0), n(objects_.size(), 0);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const auto g = particles_.group()[i];
    if (g >= objects_.size()) continue;
    sum[g] += particles_.position()[i], ++n[g];
    if (particles_.kind()[i] == kWall) sum_wall[g] += particles_.position()[i], ++n_wall[g];
  }
  for (std::size_t g = 0; g < objects_.size(); ++g) {
    auto& o = objects_[g];
    if (n_wall[g] > 0)
      o.centroid0 = sum_wall[g] / double(n_wall[g]);
    else if (n[g] > 0)
      o.centroid0 = sum[g] / double(n[g]);
    o.origin0 = o.origin = o.centroid0;
  }
}

template <int D>
void SimulationImpl<D>::add_object_placement() {
  // Which stage writes which object: one writer per object, and only wall objects move.
  std::vector<std::string> writer(objects_.size());
  bool any = false;
  for (const auto& s : stages_)
    for (const auto& f : s.stage.writes) {
      if (f.rfind("objects@", 0) != 0) continue;
      const std::string name = f.substr(8);
      std::size_t g = 0;
      while (g < object_names_.size() && object_names_[g] != name) ++g;
      if (g == object_names_.size())
        throw InputError(scene_error(scene_.file, s.path.empty() ? "/" : s.path,
                                     s.component + " writes the state of object '" + name +
                                         "', which the scene does not have"));
      const std::string who = s.component + " (" + s.stage.name + ")";
      if (!writer[g].empty())
        throw InputError(scene_error(scene_.file, s.path.empty() ? "/" : s.path,
                                     "object '" + name + "' is moved by both " + writer[g] +
                                         " and " + who + "; one component moves an object"));
      for (std::size_t i = 0; i < particles_.size(); ++i)
        if (particles_.group()[i] == g && particles_.kind()[i] != kWall)
          throw InputError(scene_error(scene_.file, s.path.empty() ? "/" : s.path,
                                       who + " moves object '" + name +
                                           "', which holds fluid particles; only wall objects "
                                           "move as rigid bodies"));
      writer[g] = who;
      objects_[g].moving = true;
      any = true;
    }
  if (!any) return;

  // Body-frame coordinates: each particle's position at t = 0.
  const VectorField body_field = particles_.add_vector("body_position", "core");
  {
    auto body = particles_.vector(body_field);
    const auto x = particles_.position();
    for (std::size_t i = 0; i < particles_.size(); ++i) body[i] = x[i];
  }
  std::vector<char> placed(objects_.size(), 0);
  for (std::size_t g = 0; g < objects_.size(); ++g) placed[g] = objects_[g].moving;

  // x = origin + R (X - origin0), u = v + w x r, a = a_o + alpha x r + w x (w x r),
  // r = x - origin (docs/physics/motion.md, 6.0), computed in 3D in both dimensions.
  auto st = new_stage({.name = "rigid_objects", .phase = Phase::boundary_motion}, "core", "", -2);
  const auto states = st.reads_objects();
  const auto body = st.reads(body_field);
  const auto groups = st.reads(field::group);
  const auto kinds = st.reads(field::kind);
  const auto position = st.updates(field::position, kWall);
  const auto velocity = st.updates(field::velocity, kWall);
  const auto acceleration = st.updates(field::acceleration, kWall);
  st.run([=, placed = std::move(placed)](StepContext<D>& c) {
    const auto objects = c[states];
    const auto X = c[body];
    const auto group = c[groups];
    const auto kind = c[kinds];
    const auto x = c[position];
    const auto u = c[velocity];
    const auto a = c[acceleration];
    for_each_particle(c.size(), [&](std::size_t i) {
      const auto g = group[i];
      if (kind[i] != kWall || g >= placed.size() || !placed[g]) return;
      const ObjectState<D>& o = objects[g];
      const Vec<D> r = o.rotation * (X[i] - o.origin0);
      const Eigen::Vector3d r3 = lift(r), w = lift_angular(o.angular_velocity);
      const Eigen::Vector3d w_r = w.cross(r3), w_w_r = w.cross(w_r);
      const bool spin_up = !o.angular_acceleration.isZero(0);
      const Eigen::Vector3d alpha_r = lift_angular(o.angular_acceleration).cross(r3);
      for (int k = 0; k < D; ++k) {
        x[i][k] = o.origin[k] + r[k];
        u[i][k] = o.velocity[k] + w_r[k];
        a[i][k] = (spin_up ? o.acceleration[k] + alpha_r[k] : o.acceleration[k]) + w_w_r[k];
      }
    });
  });
}

template void SimulationImpl<2>::initialise_objects();
template void SimulationImpl<3>::initialise_objects();
template void SimulationImpl<2>::add_object_placement();
template void SimulationImpl<3>::add_object_placement();

}  // namespace flumen
