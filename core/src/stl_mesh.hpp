// Triangle meshes from STL files (ASCII and binary), with the checks geometry needs.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace flumen {

struct Triangle {
  Eigen::Vector3d a, b, c;
  Eigen::Vector3d normal() const { return (b - a).cross(c - a).normalized(); }  // by winding
  double area() const { return 0.5 * (b - a).cross(c - a).norm(); }
};

// Reads an STL file (binary when its size is 84 + 50 n, else ASCII), scaled by `scale`.
// Throws InputError naming the file for unreadable or empty files and for degenerate
// triangles (area below 1e-12 of the squared bounding-box diagonal).
std::vector<Triangle> read_stl(const std::string& path, double scale = 1.0);
// The same for the bytes of an STL file (`path` names it in messages).
std::vector<Triangle> parse_stl(const std::string& bytes, const std::string& path,
                                double scale = 1.0);

// Number of edges used by other than exactly two triangles (0 for a closed mesh);
// vertices closer than 1e-9 of the bounding-box diagonal are the same vertex.
std::size_t open_edge_count(const std::vector<Triangle>& mesh);

// The point of the triangle nearest to p (Ericson 2005, Real-Time Collision Detection 5.1.5).
Eigen::Vector3d closest_point(const Triangle& t, const Eigen::Vector3d& p);

// Inside test for a closed mesh: parity of crossings of a ray from p.
bool inside_mesh(const std::vector<Triangle>& mesh, const Eigen::Vector3d& p);

// Inside test for a closed 2D polygon (even-odd rule); points are x0, y0, x1, y1, ...
bool inside_polygon(const std::vector<double>& xy, double x, double y);

}  // namespace flumen
