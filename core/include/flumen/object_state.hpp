// The rigid pose and motion of each geometry object, kept by the core as shared data:
// a motion, a wavemaker paddle or a floating body writes it; wall methods and probes read it.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "flumen/types.hpp"

namespace flumen {

// An angular velocity or acceleration: one number in 2D (about z, counter-clockwise
// positive), (x, y, z) in 3D.
template <int D>
using AngularVec = Eigen::Matrix<double, D == 2 ? 1 : 3, 1>;

// w x r: in 2D, w about z turns r = (x, y) into w (-y, x).
inline Vec<2> cross(const AngularVec<2>& w, const Vec<2>& r) {
  return Vec<2>(-w[0] * r.y(), w[0] * r.x());
}
inline Vec<3> cross(const AngularVec<3>& w, const Vec<3>& r) {
  return w.cross(r);
}

// The state of one rigid object (docs/physics/motion.md, 6.0). A point of the object that
// was at X at t = 0 is now at
//   x = origin + R (X - origin0),
// and the object's velocity and acceleration fields are those of a rigid body,
//   u(x) = v + w x (x - origin),
//   a(x) = a_o + alpha x (x - origin) + w x (w x (x - origin)).
// origin0 is a point of the writer's choosing, fixed for the run (a motion's centre of
// rotation, a floating body's centre of mass); velocity and acceleration are those of the
// origin. The core sets `centroid0` and `moving`; a writer sets the rest in every call.
template <int D>
struct ObjectState {
  using Rotation = Eigen::Matrix<double, D, D>;
  Vec<D> origin0 = Vec<D>::Zero();  // the body frame's origin at t = 0 (m)
  Vec<D> origin = Vec<D>::Zero();   // the same point now (m)
  Rotation rotation = Rotation::Identity();
  Vec<D> velocity = Vec<D>::Zero();                            // of the origin (m/s)
  Vec<D> acceleration = Vec<D>::Zero();                        // of the origin (m/s^2)
  AngularVec<D> angular_velocity = AngularVec<D>::Zero();      // rad/s
  AngularVec<D> angular_acceleration = AngularVec<D>::Zero();  // rad/s^2
  // The centroid of the object's particles at t = 0 (the default point of its torque).
  Vec<D> centroid0 = Vec<D>::Zero();
  // True when a stage writes this object's state (it moves, or may): its wall particles
  // are then placed by the pose at every rate evaluation. A static object keeps its
  // particles and faces exactly where they were built.
  bool moving = false;

  // The place now of the point X of the object at t = 0.
  Vec<D> to_world(const Vec<D>& X) const {
    return moving ? Vec<D>(origin + rotation * (X - origin0)) : X;
  }
  // The point x now, in the object's frame at t = 0 (the inverse of to_world).
  Vec<D> to_reference(const Vec<D>& x) const {
    return moving ? Vec<D>(origin0 + rotation.transpose() * (x - origin)) : x;
  }
  // A direction of the object at t = 0 (a face normal), now.
  Vec<D> rotate(const Vec<D>& n) const { return moving ? Vec<D>(rotation * n) : n; }
  Vec<D> velocity_at(const Vec<D>& x) const {
    return moving ? Vec<D>(velocity + cross(angular_velocity, x - origin)) : Vec<D>::Zero();
  }
  Vec<D> acceleration_at(const Vec<D>& x) const {
    if (!moving) return Vec<D>::Zero();
    const Vec<D> r = x - origin;
    return acceleration + cross(angular_acceleration, r) +
           cross(angular_velocity, cross(angular_velocity, r));
  }
  // The centroid of the object's particles now.
  Vec<D> centroid() const { return to_world(centroid0); }
};

}  // namespace flumen
