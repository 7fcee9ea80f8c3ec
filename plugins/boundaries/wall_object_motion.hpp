// The rigid motion of each wall object, as the core keeps it, for the wall methods.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "flumen/component.hpp"
#include "flumen/object_state.hpp"

namespace flumen::boundaries {

// The pose and velocity field of each wall object (ObjectState, by group), read from the
// core: x = origin + R (X - origin0) maps a point X of the object at t = 0 to its place
// now, u(x) = v + omega x (x - origin), a(x) = a_o + alpha x r + omega x (omega x r).
// Wall methods that work on the surface (ghost, semi-analytic, repulsive with normals)
// place their planes, faces and normals with it. initialise() gives the state at t = 0;
// inside a stage that declared declare_reads(), update() gives the state now.
template <int D>
class WallObjectMotion {
 public:
  void initialise(const SetupContext<D>& s) {
    initial_.assign(s.objects().begin(), s.objects().end());
    objects_ = initial_;
  }
  void declare_reads(StageBuilder<D>& stage) { states_ = stage.reads_objects(); }
  void update(const StepContext<D>& c) { objects_ = c[states_]; }

  // The point X of object g at t = 0, now.
  Vec<D> to_world(std::uint32_t g, const Vec<D>& X) const { return objects_[g].to_world(X); }
  // The point x now, in object g's frame at t = 0.
  Vec<D> to_reference(std::uint32_t g, const Vec<D>& x) const {
    return objects_[g].to_reference(x);
  }
  Vec<D> rotate(std::uint32_t g, const Vec<D>& n) const { return objects_[g].rotate(n); }
  // Wall element e of object g at t = 0, where it is now.
  WallElement<D> place(std::uint32_t g, const WallElement<D>& e) const {
    WallElement<D> now = e;
    for (int k = 0; k < e.vertex_count; ++k) now.vertex[k] = to_world(g, e.vertex[k]);
    now.normal = rotate(g, e.normal);
    return now;
  }
  Vec<D> velocity_at(std::uint32_t g, const Vec<D>& x) const { return objects_[g].velocity_at(x); }
  Vec<D> acceleration_at(std::uint32_t g, const Vec<D>& x) const {
    return objects_[g].acceleration_at(x);
  }
  // The centroids of all objects' particles now, by group (the default torque point).
  std::vector<Vec<D>> centres() const {
    std::vector<Vec<D>> c;
    for (const auto& o : objects_) c.push_back(o.centroid());
    return c;
  }
  // True when object g moves (its planes and faces must follow).
  bool moving(std::uint32_t g) const { return objects_[g].moving; }

 private:
  std::vector<ObjectState<D>> initial_;
  std::span<const ObjectState<D>> objects_;
  Reading<ObjectTable> states_;
};

}  // namespace flumen::boundaries
