// Closed-form wall integrals of the 3D Wendland C2 kernel over planar polygons.
#pragma once

#include <Eigen/Core>

namespace flumen::semi_analytic {

// For a particle at x in front of a convex planar polygon (vertices v[0..n), counter-
// clockwise seen from the side the unit normal points to, n = 3 or 4), with the 3D
// Wendland C2 kernel of smoothing length h:
//   surface = G_as = integral of W over the polygon (1/m), so grad gamma_as = G_as normal;
//   volume  = Gamma_as = the kernel mass behind the polygon (computed when asked).
// Both are zero for a particle behind the plane or beyond the support (see
// docs/physics/boundaries.md 5d.1).
//   moment  = int (x' - x_foot) W dS over the polygon (dimensionless, in its plane), with
//             x_foot the foot of the perpendicular from x (computed when asked).
struct PolygonIntegrals {
  double surface = 0, volume = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};
PolygonIntegrals polygon_integrals(const Eigen::Vector3d* v, int n, const Eigen::Vector3d& normal,
                                   const Eigen::Vector3d& x, double h, bool with_volume,
                                   bool with_moment = false);

// Clips the convex polygon v[0..n) to the half-space c.y >= bound; writes at most n + 1
// vertices to out and returns their number (0 when nothing is left).
int clip_polygon(const Eigen::Vector3d* v, int n, const Eigen::Vector3d& c, double bound,
                 Eigen::Vector3d* out);

}  // namespace flumen::semi_analytic
