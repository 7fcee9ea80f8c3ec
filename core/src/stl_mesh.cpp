// STL reading, mesh closure and point-in-mesh / point-in-polygon tests.
#include "stl_mesh.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "flumen/error.hpp"

namespace flumen {
namespace {

double diagonal(const std::vector<Triangle>& mesh) {
  Eigen::Vector3d lo = mesh[0].a, hi = mesh[0].a;
  for (const auto& t : mesh)
    for (const auto* v : {&t.a, &t.b, &t.c}) lo = lo.cwiseMin(*v), hi = hi.cwiseMax(*v);
  return (hi - lo).norm();
}

// Moller & Trumbore (1997) ray-triangle intersection; true if the ray hits at t > 0.
bool ray_hits(const Triangle& tri, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d e1 = tri.b - tri.a, e2 = tri.c - tri.a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;
  const Eigen::Vector3d s = o - tri.a;
  const double u = s.dot(p) / det;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0 || u + v > 1) return false;
  return e2.dot(q) / det > 0;
}

}  // namespace

std::vector<Triangle> read_stl(const std::string& path, double scale) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open STL file");
  return parse_stl(std::string((std::istreambuf_iterator<char>(in)), {}), path, scale);
}

std::vector<Triangle> parse_stl(const std::string& bytes, const std::string& path, double scale) {
  std::vector<Triangle> mesh;
  std::uint32_t count = 0;
  if (bytes.size() >= 84) std::memcpy(&count, bytes.data() + 80, 4);
  if (bytes.size() >= 84 && bytes.size() == 84 + 50 * static_cast<std::size_t>(count)) {
    for (std::uint32_t k = 0; k < count; ++k) {
      float v[12];
      std::memcpy(v, bytes.data() + 84 + 50 * static_cast<std::size_t>(k), sizeof v);
      Triangle t;
      t.a = Eigen::Vector3d(v[3], v[4], v[5]) * scale;
      t.b = Eigen::Vector3d(v[6], v[7], v[8]) * scale;
      t.c = Eigen::Vector3d(v[9], v[10], v[11]) * scale;
      mesh.push_back(t);
    }
  } else {
    std::istringstream is(bytes);
    std::string word;
    std::vector<Eigen::Vector3d> vertices;
    while (is >> word) {
      if (word != "vertex") continue;
      Eigen::Vector3d v;
      if (!(is >> v[0] >> v[1] >> v[2]))
        throw InputError(path + ": malformed ASCII STL (a vertex without three numbers)");
      vertices.push_back(v * scale);
    }
    if (vertices.size() % 3 != 0)
      throw InputError(path + ": malformed ASCII STL (vertex count not a multiple of 3)");
    for (std::size_t k = 0; k < vertices.size(); k += 3)
      mesh.push_back({vertices[k], vertices[k + 1], vertices[k + 2]});
  }
  if (mesh.empty()) throw InputError(path + ": no triangles in the STL file");
  const double d = diagonal(mesh);
  for (std::size_t k = 0; k < mesh.size(); ++k)
    if (!(mesh[k].area() > 1e-12 * d * d))
      throw InputError(path + ": triangle " + std::to_string(k) + " is degenerate (area " +
                       std::to_string(mesh[k].area()) + ")");
  return mesh;
}

std::size_t open_edge_count(const std::vector<Triangle>& mesh) {
  const double tol = 1e-9 * diagonal(mesh);
  using Key = std::tuple<long long, long long, long long>;
  auto key = [&](const Eigen::Vector3d& v) {
    return Key{std::llround(v[0] / tol), std::llround(v[1] / tol), std::llround(v[2] / tol)};
  };
  std::map<std::pair<Key, Key>, int> edges;
  for (const auto& t : mesh) {
    const Key k[3] = {key(t.a), key(t.b), key(t.c)};
    for (int e = 0; e < 3; ++e) {
      Key p = k[e], q = k[(e + 1) % 3];
      if (q < p) std::swap(p, q);
      ++edges[{p, q}];
    }
  }
  std::size_t open = 0;
  for (const auto& [e, n] : edges) open += n != 2;
  return open;
}

Eigen::Vector3d closest_point(const Triangle& t, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return t.a;
  const Eigen::Vector3d bp = p - t.b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return t.b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return t.a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - t.c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return t.c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return t.a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return t.b + (t.c - t.b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1 / (va + vb + vc);
  return t.a + ab * (vb * denom) + ac * (vc * denom);
}

bool inside_mesh(const std::vector<Triangle>& mesh, const Eigen::Vector3d& p) {
  // An irrational direction makes hits exactly on edges or vertices improbable.
  const Eigen::Vector3d d =
      Eigen::Vector3d(1.0, std::sqrt(2.0) * 1e-3, std::sqrt(3.0) * 1e-3).normalized();
  int crossings = 0;
  for (const auto& t : mesh) crossings += ray_hits(t, p, d);
  return crossings % 2 == 1;
}

bool inside_polygon(const std::vector<double>& xy, double x, double y) {
  const std::size_t n = xy.size() / 2;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = xy[2 * i], yi = xy[2 * i + 1], xj = xy[2 * j], yj = xy[2 * j + 1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

}  // namespace flumen
