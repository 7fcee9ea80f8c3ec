// Newton-Euler dynamics of one rigid body (docs/physics/coupling.md 7.2).
#include "rigid_body_dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace flumen::bodies {
namespace {

// The axis that a 2D body, or a 3D planar one, turns about: z in 2D, y in 3D.
int rotation_axis(int dimension) {
  return dimension == 2 ? 2 : 1;
}
int up_axis(int dimension) {
  return dimension - 1;
}

}  // namespace

BodyAccelerations newton_euler(const MassProperties& body, const RigidBodyState& state,
                               const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
                               Freedom freedom, int dimension) {
  BodyAccelerations a;
  a.linear = force / body.mass;
  const Eigen::Matrix3d R = state.orientation.toRotationMatrix();
  const Eigen::Matrix3d I = R * body.inertia * R.transpose();
  const bool one_axis = dimension == 2 || freedom == Freedom::planar;
  if (one_axis) {
    const int k = rotation_axis(dimension);
    a.angular[k] = torque[k] / I(k, k);
  } else {
    const Eigen::Vector3d& w = state.angular_velocity;
    a.angular = I.ldlt().solve(torque - w.cross(I * w));
  }
  // Hold the fixed components.
  if (freedom == Freedom::heave) {
    const double up = a.linear[up_axis(dimension)];
    a.linear.setZero();
    a.linear[up_axis(dimension)] = up;
    a.angular.setZero();
  } else if (dimension == 3 && freedom == Freedom::planar) {
    a.linear[1] = 0;
  } else if (dimension == 2) {
    a.linear[2] = 0;
  }
  return a;
}

void constrain(RigidBodyState& state, Freedom freedom, int dimension) {
  Eigen::Vector3d keep_v = Eigen::Vector3d::Ones(), keep_w = Eigen::Vector3d::Ones();
  if (freedom == Freedom::heave) {
    keep_v.setZero();
    keep_v[up_axis(dimension)] = 1;
    keep_w.setZero();
  } else if (dimension == 2 || freedom == Freedom::planar) {
    keep_w.setZero();
    keep_w[rotation_axis(dimension)] = 1;
    if (dimension == 2) keep_v[2] = 0;
    if (dimension == 3) keep_v[1] = 0;
  }
  state.velocity = state.velocity.cwiseProduct(keep_v);
  state.angular_velocity = state.angular_velocity.cwiseProduct(keep_w);
}

void drift(RigidBodyState& state, double dt) {
  state.centre += dt * state.velocity;
  const Eigen::Vector3d& w = state.angular_velocity;
  state.angle += dt * w.z();
  const double turn = w.norm() * dt;
  if (turn > 0) {
    state.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(turn, w / w.norm())) * state.orientation;
    state.orientation.normalize();
  }
}

Eigen::Vector3d roll_pitch_yaw(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  return {roll, pitch, yaw};
}

}  // namespace flumen::bodies
