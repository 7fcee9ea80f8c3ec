// Where a point lies against a planar wall face: the signed distance from the face's
// plane and whether its foot falls within the face (for body.rigid's contact).
#pragma once

#include <cmath>

#include "flumen/wall_surface.hpp"

namespace flumen::bodies {

// d = (x - v0) . n, positive on the fluid side; true when the foot of x on the plane lies
// within the face grown by `margin` on every side. 2D: a segment; 3D: a convex triangle or
// quadrilateral, counter-clockwise seen from the fluid side.
template <int D>
bool over_face(const WallElement<D>& e, const Vec<D>& x, double margin, double& distance) {
  distance = (x - e.vertex[0]).dot(e.normal);
  if constexpr (D == 2) {
    const Vec<2> t = e.vertex[1] - e.vertex[0];
    const double length = std::sqrt(t.squaredNorm());
    const double s = (x - e.vertex[0]).dot(t) / length;
    return s >= -margin && s <= length + margin;
  } else {
    for (int k = 0; k < e.vertex_count; ++k) {
      const Vec<3>& a = e.vertex[k];
      const Vec<3>& b = e.vertex[(k + 1) % e.vertex_count];
      const Vec<3> inward = e.normal.cross(b - a).normalized();
      if ((x - a).dot(inward) < -margin) return false;
    }
    return true;
  }
}

}  // namespace flumen::bodies
