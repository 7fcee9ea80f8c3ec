// The rigid motion of each wall object, recovered from its wall particles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "flumen/component.hpp"
#include "flumen/particle_store.hpp"

namespace flumen::boundaries {

// Pose and velocity field of each wall object as a rigid body, fitted to its wall
// particles (which a motion component moves): x = c + R (X - c0) maps a point X of the
// object at t = 0 to its place now, u(x) = v + omega x (x - c) and
// a(x) = a_c + alpha x (x - c) + omega x (omega x (x - c)). R is the least-squares
// rotation of Kabsch (1976), Acta Cryst. A32:922; omega and alpha the least-squares
// angular velocity and acceleration. Wall methods that work on the surface (ghost,
// semi-analytic) place their planes and faces with it. Wall particles that do not move
// as one rigid body are refused.
template <int D>
class WallObjectMotion {
 public:
  using Matrix = Eigen::Matrix<double, D, D>;
  // Records the reference (t = 0) positions of the wall particles of objects 0..n-1.
  void initialise(const ParticleStore<D>& p, std::size_t objects, std::string owner);
  // Fits the motion of every object to the current wall particles; with `check_rigid`,
  // throws when an object's particle velocities are not those of a rigid body.
  void update(const ParticleStore<D>& p, bool check_rigid = true);
  // The same inside a stage: declare_reads() on the stage's builder first. Without
  // `accelerations` the fit leaves a and alpha at zero (acceleration_at() is then 0).
  void declare_reads(StageBuilder<D>& stage, bool accelerations = true);
  void update(const StepContext<D>& c, bool check_rigid = true);

  // The point X of object g at t = 0, now.
  Vec<D> to_world(std::uint32_t g, const Vec<D>& X) const {
    return pose_[g].c + pose_[g].R * (X - pose_[g].c0);
  }
  // The point x now, in object g's frame at t = 0.
  Vec<D> to_reference(std::uint32_t g, const Vec<D>& x) const {
    return pose_[g].c0 + pose_[g].R.transpose() * (x - pose_[g].c);
  }
  Vec<D> rotate(std::uint32_t g, const Vec<D>& n) const { return pose_[g].R * n; }
  Vec<D> velocity_at(std::uint32_t g, const Vec<D>& x) const {
    return pose_[g].v + cross(pose_[g].omega, x - pose_[g].c);
  }
  Vec<D> acceleration_at(std::uint32_t g, const Vec<D>& x) const {
    const Pose& q = pose_[g];
    const Vec<D> r = x - q.c;
    return q.a + cross(q.alpha, r) + cross(q.omega, cross(q.omega, r));
  }
  // The centroid of object g's wall particles now.
  const Vec<D>& centre(std::uint32_t g) const { return pose_[g].c; }
  // The centroids of all objects now, by group.
  std::vector<Vec<D>> centres() const {
    std::vector<Vec<D>> c;
    for (const auto& q : pose_) c.push_back(q.c);
    return c;
  }
  // True when object g has moved or moves (its planes and faces must follow).
  bool moving(std::uint32_t g) const { return pose_[g].moving; }

 private:
  struct Pose {
    Vec<D> c0 = Vec<D>::Zero(), c = Vec<D>::Zero(), v = Vec<D>::Zero(), a = Vec<D>::Zero();
    Matrix R = Matrix::Identity();
    Eigen::Vector3d omega = Eigen::Vector3d::Zero(), alpha = Eigen::Vector3d::Zero();
    bool moving = false;
  };
  static Vec<D> cross(const Eigen::Vector3d& w, const Vec<D>& r) {
    if constexpr (D == 2)
      return Vec<2>(-w.z() * r.y(), w.z() * r.x());
    else
      return w.cross(r);
  }
  // The least-squares omega with sum_i r_i x (w x r_i) = sum_i r_i x q_i.
  static Eigen::Vector3d angular(const Eigen::Matrix3d& inertia, const Eigen::Vector3d& moment);

  void fit(std::span<const Vec<D>> x, std::span<const Vec<D>> u, std::span<const Vec<D>> a,
           std::span<const std::uint64_t> id, std::span<const std::uint8_t> kind,
           std::span<const std::uint32_t> group, bool check_rigid);

  std::string owner_;
  std::vector<Pose> pose_;
  Reading<VectorField> x_, u_, a_;
  bool accelerations_ = true;
  Reading<IdColumn> id_;
  Reading<KindColumn> kind_;
  Reading<GroupColumn> group_;
  std::vector<Vec<D>> reference_;  // by particle id (ids are 0..n-1); walls only
};

}  // namespace flumen::boundaries
