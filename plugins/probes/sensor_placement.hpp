// Where a point sensor may sit: inside the domain, not inside a wall object.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "flumen/error.hpp"
#include "flumen/types.hpp"
#include "flumen/wall_surface.hpp"

namespace flumen::probes {

// The point of the planar element e nearest to x (a segment in 2D; a convex triangle or
// quadrilateral in 3D: the projection when it falls inside, else the nearest edge point).
template <int D>
Vec<D> nearest_point(const WallElement<D>& e, const Vec<D>& x) {
  auto on_segment = [&](const Vec<D>& a, const Vec<D>& b) {
    const Vec<D> ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return Vec<D>(a + s * ab);
  };
  if constexpr (D == 2) {
    return on_segment(e.vertex[0], e.vertex[1]);
  } else {
    const Vec<3> n = e.normal;
    const Vec<3> p = x - n.dot(x - e.vertex[0]) * n;
    bool inside = true;
    for (int k = 0; k < e.vertex_count && inside; ++k) {
      const Vec<3>& a = e.vertex[k];
      const Vec<3>& b = e.vertex[(k + 1) % e.vertex_count];
      inside = (b - a).cross(p - a).dot(n) >= 0;  // counter-clockwise seen from the fluid
    }
    if (inside) return p;
    Vec<3> best = e.vertex[0];
    double d2 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < e.vertex_count; ++k) {
      const Vec<3> q = on_segment(e.vertex[k], e.vertex[(k + 1) % e.vertex_count]);
      if ((x - q).squaredNorm() < d2) d2 = (x - q).squaredNorm(), best = q;
    }
    return best;
  }
}

// The name of the wall object whose surface x lies behind by more than `tolerance` (m),
// judged by the nearest face (of the faces equally near, the one x is most clearly in
// front of or behind); "" when x is in front of every nearest face, on it, or there are
// no walls.
template <int D>
std::string wall_object_containing(const std::vector<WallSurface<D>>& surfaces, const Vec<D>& x,
                                   double tolerance) {
  double best = std::numeric_limits<double>::infinity(), side = 0;
  std::string name;
  for (const auto& s : surfaces)
    for (const auto& f : s.faces) {
      const Vec<D> q = nearest_point(f, x);
      const double d = (x - q).norm(), n = f.normal.dot(x - q);
      const double tie = 1e-12 * (1 + best);
      if (d < best - tie || (d <= best + tie && std::abs(n) > std::abs(side))) {
        best = std::min(best, d), side = n, name = s.name;
      }
    }
  return side < -tolerance ? name : "";
}

// "(x, y)" for messages.
template <int D>
std::string format_point(const Vec<D>& x) {
  std::ostringstream os;
  for (int k = 0; k < D; ++k) os << (k ? ", " : "(") << x[k];
  os << ")";
  return os.str();
}

}  // namespace flumen::probes
