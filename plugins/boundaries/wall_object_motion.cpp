// Rigid motion of wall objects from their wall particles (Kabsch fit).
#include "wall_object_motion.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "flumen/error.hpp"

namespace flumen::boundaries {
namespace {

Eigen::Vector3d lift(const Vec<2>& r) {
  return {r.x(), r.y(), 0};
}
Eigen::Vector3d lift(const Vec<3>& r) {
  return r;
}

}  // namespace

template <int D>
void WallObjectMotion<D>::initialise(const ParticleStore<D>& p, std::size_t objects,
                                     std::string owner) {
  owner_ = std::move(owner);
  pose_.assign(objects, Pose{});
  const auto x = p.position();
  const auto id = p.id();
  const auto kind = p.kind();
  std::uint64_t top = 0;
  for (std::size_t i = 0; i < x.size(); ++i) top = std::max(top, id[i] + 1);
  reference_.assign(top, Vec<D>::Zero());
  std::vector<std::size_t> count(objects, 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (kind[i] != kWall || p.group()[i] >= objects) continue;
    reference_[id[i]] = x[i];
    pose_[p.group()[i]].c0 += x[i];
    ++count[p.group()[i]];
  }
  for (std::size_t g = 0; g < objects; ++g)
    if (count[g] > 0) pose_[g].c0 /= double(count[g]), pose_[g].c = pose_[g].c0;
}

template <int D>
Eigen::Vector3d WallObjectMotion<D>::angular(const Eigen::Matrix3d& inertia,
                                             const Eigen::Vector3d& moment) {
  // Minimum-norm solution: a planar object in 2D has only the z row.
  return Eigen::JacobiSVD<Eigen::Matrix3d>(inertia, Eigen::ComputeFullU | Eigen::ComputeFullV)
      .solve(moment);
}

template <int D>
void WallObjectMotion<D>::update(const ParticleStore<D>& p, bool check_rigid) {
  fit(p.position(), p.velocity(), p.acceleration(), p.id(), p.kind(), p.group(), check_rigid);
}

template <int D>
void WallObjectMotion<D>::declare_reads(StageBuilder<D>& stage, bool accelerations) {
  accelerations_ = accelerations;
  x_ = stage.reads(field::position, kWall);
  u_ = stage.reads(field::velocity, kWall);
  if (accelerations) a_ = stage.reads(field::acceleration, kWall);
  id_ = stage.reads(field::id);
  kind_ = stage.reads(field::kind);
  group_ = stage.reads(field::group);
}

template <int D>
void WallObjectMotion<D>::update(const StepContext<D>& c, bool check_rigid) {
  fit(c[x_], c[u_], accelerations_ ? c[a_] : std::span<const Vec<D>>(), c[id_], c[kind_], c[group_],
      check_rigid);
}

template <int D>
void WallObjectMotion<D>::fit(std::span<const Vec<D>> x, std::span<const Vec<D>> u,
                              std::span<const Vec<D>> a, std::span<const std::uint64_t> id,
                              std::span<const std::uint8_t> kind,
                              std::span<const std::uint32_t> group, bool check_rigid) {
  const std::size_t objects = pose_.size();
  // Centroid, mean velocity and acceleration; whether anything moved.
  std::vector<std::size_t> count(objects, 0);
  for (auto& q : pose_) q.c.setZero(), q.v.setZero(), q.a.setZero(), q.moving = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (kind[i] != kWall || group[i] >= objects) continue;
    Pose& q = pose_[group[i]];
    q.c += x[i], q.v += u[i];
    if (!a.empty()) q.a += a[i];
    q.moving = q.moving || x[i] != reference_[id[i]] || u[i] != Vec<D>::Zero();
    ++count[group[i]];
  }
  for (std::size_t g = 0; g < objects; ++g) {
    Pose& q = pose_[g];
    if (count[g] == 0 || !q.moving) {
      q.c = q.c0, q.v.setZero(), q.a.setZero(), q.R.setIdentity();
      q.omega.setZero(), q.alpha.setZero();
      continue;
    }
    q.c /= double(count[g]), q.v /= double(count[g]), q.a /= double(count[g]);
  }
  // Rotation (Kabsch): H = sum (X - c0)(x - c)^T = U S V^T, R = V diag(1, .., det) U^T;
  // angular velocity and acceleration from the moments of u and a about c.
  std::vector<Matrix> H(objects, Matrix::Zero());
  std::vector<Eigen::Matrix3d> inertia(objects, Eigen::Matrix3d::Zero());
  std::vector<Eigen::Vector3d> mu(objects, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (kind[i] != kWall || group[i] >= objects || !pose_[group[i]].moving) continue;
    const Pose& q = pose_[group[i]];
    const Vec<D> r = x[i] - q.c;
    H[group[i]] += (reference_[id[i]] - q.c0) * r.transpose();
    const Eigen::Vector3d r3 = lift(r);
    inertia[group[i]] += r3.squaredNorm() * Eigen::Matrix3d::Identity() - r3 * r3.transpose();
    mu[group[i]] += r3.cross(lift(Vec<D>(u[i] - q.v)));
  }
  for (std::size_t g = 0; g < objects; ++g) {
    Pose& q = pose_[g];
    if (!q.moving) continue;
    const Eigen::JacobiSVD<Matrix> svd(H[g], Eigen::ComputeFullU | Eigen::ComputeFullV);
    Matrix S = Matrix::Identity();
    S(D - 1, D - 1) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
    q.R = svd.matrixV() * S * svd.matrixU().transpose();
    q.omega = angular(inertia[g], mu[g]);
    if constexpr (D == 2) q.omega.x() = q.omega.y() = 0;
    mu[g].setZero();
  }
  // alpha from a - a_c - omega x (omega x r) (without accelerations: alpha = 0).
  for (std::size_t i = 0; i < (a.empty() ? 0 : x.size()); ++i) {
    if (kind[i] != kWall || group[i] >= objects || !pose_[group[i]].moving) continue;
    const Pose& q = pose_[group[i]];
    const Vec<D> r = x[i] - q.c;
    const Vec<D> rest = a[i] - q.a - cross(q.omega, cross(q.omega, r));
    mu[group[i]] += lift(r).cross(lift(rest));
  }
  for (std::size_t g = 0; g < objects; ++g) {
    if (!pose_[g].moving) continue;
    pose_[g].alpha = angular(inertia[g], mu[g]);
    if constexpr (D == 2) pose_[g].alpha.x() = pose_[g].alpha.y() = 0;
  }
  if (!check_rigid) return;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (kind[i] != kWall || group[i] >= objects || !pose_[group[i]].moving) continue;
    const Pose& q = pose_[group[i]];
    const Vec<D> r = x[i] - q.c;
    const double scale = q.v.norm() + q.omega.norm() * r.norm();
    if ((u[i] - velocity_at(group[i], x[i])).norm() > 1e-9 + 1e-6 * scale ||
        (x[i] - to_world(group[i], reference_[id[i]])).norm() > 1e-6 * (1 + r.norm()))
      throw SimulationError(owner_ + ": wall object " + std::to_string(group[i]) +
                            " does not move as one rigid body (wall particle id " +
                            std::to_string(id[i]) +
                            "); surface wall methods need rigid wall objects");
  }
}

template class WallObjectMotion<2>;
template class WallObjectMotion<3>;

}  // namespace flumen::boundaries
