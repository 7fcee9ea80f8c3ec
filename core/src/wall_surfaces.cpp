// Surface elements of wall objects, for the wall methods that integrate over the wall.
#include <algorithm>
#include <cmath>

#include "geometry.hpp"

namespace flumen {
namespace {

long pieces(double length, double dp) {
  return std::max(1L, std::lround(length / dp));
}

// Appends the 2D segment a -> b cut into pieces of about dp, with normal n.
void add_segment(WallSurface<2>& s, const Vec<2>& a, const Vec<2>& b, const Vec<2>& n, double dp) {
  WallElement<2> face;
  face.vertex[0] = a, face.vertex[1] = b, face.vertex_count = 2, face.normal = n;
  s.faces.push_back(face);
  const long k = pieces((b - a).norm(), dp);
  for (long i = 0; i < k; ++i) {
    WallElement<2> e;
    e.vertex[0] = a + (b - a) * (double(i) / k);
    e.vertex[1] = a + (b - a) * (double(i + 1) / k);
    e.vertex_count = 2;
    e.normal = n;
    s.elements.push_back(e);
  }
}

// Appends the 3D triangle a, b, c (counter-clockwise seen from the fluid) as elements,
// split into four by its edge midpoints until no edge is longer than 1.5 dp.
void add_triangle_elements(WallSurface<3>& s, const Vec<3>& a, const Vec<3>& b, const Vec<3>& c,
                           const Vec<3>& n, double dp) {
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  if (longest > 1.5 * dp) {
    const Vec<3> ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
    add_triangle_elements(s, a, ab, ca, n, dp);
    add_triangle_elements(s, ab, b, bc, n, dp);
    add_triangle_elements(s, ca, bc, c, n, dp);
    add_triangle_elements(s, ab, bc, ca, n, dp);
    return;
  }
  WallElement<3> e;
  e.vertex[0] = a, e.vertex[1] = b, e.vertex[2] = c;
  e.vertex_count = 3;
  e.normal = n;
  s.elements.push_back(e);
}

// The face a, b, c and its elements.
void add_triangle(WallSurface<3>& s, const Vec<3>& a, const Vec<3>& b, const Vec<3>& c,
                  const Vec<3>& n, double dp) {
  WallElement<3> face;
  face.vertex[0] = a, face.vertex[1] = b, face.vertex[2] = c, face.vertex_count = 3;
  face.normal = n;
  s.faces.push_back(face);
  add_triangle_elements(s, a, b, c, n, dp);
}

// Faces of the box [lo, hi]: normals point inside for a tank (wall_box), outside for a
// solid block; `skip_top` leaves out the upper face along the last axis.
template <int D>
void add_box_faces(WallSurface<D>& s, const Vec<D>& lo, const Vec<D>& hi, bool fluid_inside,
                   bool skip_top, double dp) {
  for (int d = 0; d < D; ++d)
    for (int side = 0; side < 2; ++side) {
      if (skip_top && d == D - 1 && side == 1) continue;
      Vec<D> n = Vec<D>::Zero();
      n[d] = (side == 0) == fluid_inside ? 1.0 : -1.0;
      const double plane = side == 0 ? lo[d] : hi[d];
      if constexpr (D == 2) {
        const int u = 1 - d;
        Vec<2> a, b;
        a[d] = b[d] = plane;
        a[u] = lo[u], b[u] = hi[u];
        add_segment(s, a, b, n, dp);
      } else {
        int u = (d + 1) % 3, v = (d + 2) % 3;  // e_u x e_v = e_d
        if (n[d] < 0) std::swap(u, v);         // counter-clockwise seen from the fluid
        WallElement<3> face;
        face.vertex_count = 4;
        face.normal = n;
        const double fu[4] = {lo[u], hi[u], hi[u], lo[u]}, fv[4] = {lo[v], lo[v], hi[v], hi[v]};
        for (int k = 0; k < 4; ++k) {
          face.vertex[k][d] = plane;
          face.vertex[k][u] = fu[k];
          face.vertex[k][v] = fv[k];
        }
        s.faces.push_back(face);
        const long nu = pieces(hi[u] - lo[u], dp), nv = pieces(hi[v] - lo[v], dp);
        for (long i = 0; i < nu; ++i)
          for (long j = 0; j < nv; ++j) {
            WallElement<3> e;
            e.vertex_count = 4;
            e.normal = n;
            const double u0 = lo[u] + (hi[u] - lo[u]) * i / nu,
                         u1 = lo[u] + (hi[u] - lo[u]) * (i + 1) / nu;
            const double v0 = lo[v] + (hi[v] - lo[v]) * j / nv,
                         v1 = lo[v] + (hi[v] - lo[v]) * (j + 1) / nv;
            const double us[4] = {u0, u1, u1, u0}, vs[4] = {v0, v0, v1, v1};
            for (int k = 0; k < 4; ++k) {
              e.vertex[k][d] = plane;
              e.vertex[k][u] = us[k];
              e.vertex[k][v] = vs[k];
            }
            s.elements.push_back(e);
          }
      }
    }
}

}  // namespace

template <int D>
std::vector<WallSurface<D>> build_wall_surfaces(const std::vector<GeometryObject>& objects,
                                                double dp) {
  std::vector<WallSurface<D>> surfaces;
  for (std::uint32_t k = 0; k < objects.size(); ++k) {
    const auto& o = objects[k];
    if (o.fluid) continue;
    WallSurface<D> s;
    s.name = o.name;
    s.group = k;
    Vec<D> lo, hi;
    for (int d = 0; d < D; ++d) lo[d] = o.lo[d], hi[d] = o.hi[d];
    if (o.type == "wall_box") {
      add_box_faces<D>(s, lo, hi, true, o.params.boolean("open_top"), dp);
    } else if (o.type == "wall_block") {
      add_box_faces<D>(s, lo, hi, false, false, dp);
      const Eigen::Matrix<double, D, D> R = block_rotation<D>(o);
      if (!R.isIdentity(0)) {
        const Vec<D> c = block_centre<D>(o);
        for (auto* list : {&s.faces, &s.elements})
          for (auto& e : *list) {
            for (int v = 0; v < e.vertex_count; ++v) e.vertex[v] = c + R * (e.vertex[v] - c);
            e.normal = R * e.normal;
          }
      }
    } else if constexpr (D == 2) {
      if (o.type == "wall_polyline") {
        const auto& xy = o.params.vector("points");
        const std::size_t np = xy.size() / 2;
        const std::size_t segments = o.params.boolean("closed") ? np : np - 1;
        const double side = o.params.string("fluid_side") == "left" ? 1.0 : -1.0;
        for (std::size_t i = 0; i < segments; ++i) {
          const std::size_t j = (i + 1) % np;
          const Vec<2> a(xy[2 * i], xy[2 * i + 1]), b(xy[2 * j], xy[2 * j + 1]);
          const Vec<2> t = (b - a).normalized();
          add_segment(s, a, b, side * Vec<2>(-t[1], t[0]), dp);
        }
      }
    } else {
      if (o.type == "wall_mesh") {
        // "inside": the fluid is opposite to the triangles' counter-clockwise normals.
        const bool fluid_inside = o.params.string("fluid_side") == "inside";
        for (const auto& t : o.mesh) {
          if (fluid_inside)
            add_triangle(s, t.a, t.c, t.b, -t.normal(), dp);
          else
            add_triangle(s, t.a, t.b, t.c, t.normal(), dp);
        }
      }
    }
    surfaces.push_back(std::move(s));
  }
  return surfaces;
}

template std::vector<WallSurface<2>> build_wall_surfaces<2>(const std::vector<GeometryObject>&,
                                                            double);
template std::vector<WallSurface<3>> build_wall_surfaces<3>(const std::vector<GeometryObject>&,
                                                            double);

}  // namespace flumen
