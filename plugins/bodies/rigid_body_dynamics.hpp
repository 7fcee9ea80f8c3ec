// Newton-Euler dynamics of one rigid body, in 3D coordinates for both dimensions (a 2D
// body moves in x, y and turns about z): the state, its drift and the accelerations that
// a force and a torque give (docs/physics/coupling.md 7.2).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace flumen::bodies {

// Which degrees of freedom move: heave (the vertical translation only), planar (2D: x,
// y and the rotation about z; 3D: x, z and the rotation about y) or free (2D: as planar;
// 3D: all six).
enum class Freedom { heave, planar, free };

// Mass (kg; kg per metre of span in 2D) and the inertia tensor about the centre of mass
// in the body's axes, which are the world axes at t = 0 (kg m^2; per metre in 2D, where
// only the zz entry is used).
struct MassProperties {
  double mass = 0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();
};

// The pose and velocity of the body: centre of mass, its velocity, the orientation (body
// to world) and the angular velocity in world axes. `angle` is the rotation about z
// accumulated in 2D (not wrapped to +-pi).
struct RigidBodyState {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  double angle = 0;
};

struct BodyAccelerations {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();   // of the centre (m/s^2)
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();  // world axes (rad/s^2)
};

// M dV/dt = F and, in world axes with I_w = R I_b R^T, I_w dw/dt = T - w x I_w w (the
// Euler equations; docs/physics/coupling.md 7.2, written in the world frame), then the components
// that `freedom` holds fixed set to zero. With one rotation axis (2D, or 3D planar) the
// gyroscopic term is left out: dw/dt = T_axis / I_axis.
BodyAccelerations newton_euler(const MassProperties& body, const RigidBodyState& state,
                               const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
                               Freedom freedom, int dimension);

// Zeroes the velocity components that `freedom` holds fixed.
void constrain(RigidBodyState& state, Freedom freedom, int dimension);

// X += dt V and q <- exp(dt w / 2) q: the rotation by the angle |w| dt about w applied
// in world axes (q^(n+1) = q^n (x) exp(dt w_b / 2) in body axes, w_b = R^T w), then
// q renormalised.
void drift(RigidBodyState& state, double dt);

// Roll, pitch and yaw (rad) of the orientation: rotations about x, y, z applied in the
// order x, then y, then z (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Vector3d roll_pitch_yaw(const Eigen::Quaterniond& q);

}  // namespace flumen::bodies
