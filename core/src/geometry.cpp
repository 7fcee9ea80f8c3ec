// Particle generation from geometry objects: lattice fill of fluid, layered walls.
#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include <Eigen/Geometry>

#include "flumen/cell_linked_list.hpp"
#include "flumen/error.hpp"
#include "flumen/log.hpp"

namespace flumen {
namespace {

struct TypeInfo {
  const char* type;
  const Schema& (*schema)();
  bool fluid;
  int dimension;  // 0: any
};

const TypeInfo kTypes[] = {
    {"fluid_box", fluid_box_schema, true, 0},    {"fluid_polygon", fluid_polygon_schema, true, 2},
    {"fluid_mesh", fluid_mesh_schema, true, 3},  {"wall_box", wall_box_schema, false, 0},
    {"wall_block", wall_block_schema, false, 0}, {"wall_polyline", wall_polyline_schema, false, 2},
    {"wall_mesh", wall_mesh_schema, false, 3},
};

std::string known_types() {
  std::string s;
  for (const auto& t : kTypes) s += (s.empty() ? "" : ", ") + std::string(t.type);
  return s;
}

// Bounding box of the object, from min/max, points or the mesh.
void bounding_box(GeometryObject& o, int dim, const std::string& file) {
  if (o.params.has("min")) {
    o.lo = o.params.vector("min");
    o.hi = o.params.vector("max");
    for (int d = 0; d < dim; ++d)
      if (!(o.hi[d] > o.lo[d]))
        throw InputError(
            scene_error(file, o.path + "/max",
                        "max must exceed min along every axis (axis " + std::to_string(d) + ")"));
    return;
  }
  o.lo.assign(dim, INFINITY);
  o.hi.assign(dim, -INFINITY);
  if (o.params.has("points")) {
    const auto& xy = o.params.vector("points");
    if (xy.size() % 2 != 0 || xy.size() < (o.fluid ? 6u : 4u))
      throw InputError(scene_error(file, o.path + "/points",
                                   "expected x0, y0, x1, y1, ... with at least " +
                                       std::string(o.fluid ? "3" : "2") + " points"));
    for (std::size_t k = 0; k < xy.size(); ++k) {
      o.lo[k % 2] = std::min(o.lo[k % 2], xy[k]);
      o.hi[k % 2] = std::max(o.hi[k % 2], xy[k]);
    }
    for (std::size_t k = 0; k + 3 < xy.size() + 2 && k + 2 < xy.size(); k += 2)
      if (xy[k] == xy[k + 2] && xy[k + 1] == xy[k + 3])
        throw InputError(scene_error(file, o.path + "/points",
                                     "points " + std::to_string(k / 2) + " and " +
                                         std::to_string(k / 2 + 1) +
                                         " coincide (a zero-length segment)"));
    return;
  }
  for (const auto& t : o.mesh)
    for (const auto* v : {&t.a, &t.b, &t.c})
      for (int d = 0; d < 3; ++d)
        o.lo[d] = std::min(o.lo[d], (*v)[d]), o.hi[d] = std::max(o.hi[d], (*v)[d]);
}

}  // namespace

template <int D>
Eigen::Matrix<double, D, D> block_rotation(const GeometryObject& o) {
  Eigen::Matrix<double, D, D> R = Eigen::Matrix<double, D, D>::Identity();
  if (o.type != "wall_block" || o.params.number("angle") == 0) return R;
  const double a = o.params.number("angle") * std::numbers::pi / 180;
  if constexpr (D == 2) {
    R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  } else {
    const auto& v = o.params.vector("axis");
    const Eigen::Vector3d axis(v[0], v[1], v[2]);
    R = Eigen::AngleAxisd(a, axis.normalized()).toRotationMatrix();
  }
  return R;
}
template <int D>
Vec<D> block_centre(const GeometryObject& o) {
  Vec<D> c;
  for (int d = 0; d < D; ++d) c[d] = 0.5 * (o.lo[d] + o.hi[d]);
  return c;
}
template Eigen::Matrix<double, 2, 2> block_rotation<2>(const GeometryObject&);
template Eigen::Matrix<double, 3, 3> block_rotation<3>(const GeometryObject&);
template Vec<2> block_centre<2>(const GeometryObject&);
template Vec<3> block_centre<3>(const GeometryObject&);

std::vector<GeometryObject> parse_geometry(const Scene& scene) {
  std::vector<GeometryObject> objects;
  const auto& g = scene.root.at("geometry");
  const auto scene_dir = std::filesystem::path(scene.file).parent_path();
  for (std::size_t k = 0; k < g.size(); ++k) {
    const std::string path = "/geometry/" + std::to_string(k);
    const auto& o = g[k];
    if (!o.is_object() || !o.contains("type") || !o.at("type").is_string())
      throw InputError(
          scene_error(scene.file, path, "expected an object with a \"type\": " + known_types()));
    const std::string type = o.at("type").get<std::string>();
    const TypeInfo* info = nullptr;
    for (const auto& t : kTypes)
      if (type == t.type) info = &t;
    if (!info)
      throw InputError(
          scene_error(scene.file, path + "/type",
                      "unknown geometry type '" + type + "'; known: " + known_types()));
    if (info->dimension != 0 && info->dimension != scene.dimension)
      throw InputError(
          scene_error(scene.file, path + "/type",
                      "'" + type + "' is for " + std::to_string(info->dimension) + "D scenes"));
    GeometryObject obj;
    obj.type = type;
    obj.path = path;
    obj.params = validate_parameters(info->schema(), o, scene.file, path, type, scene.dimension);
    obj.fluid = info->fluid;
    if (obj.fluid) {
      obj.sediment = obj.params.string("phase") == "sediment";
      obj.rest_density = obj.params.number("density");
    }
    obj.name = obj.params.string("name").empty() ? type + "_" + std::to_string(k)
                                                 : obj.params.string("name");
    for (const auto& other : objects)
      if (other.name == obj.name)
        throw InputError(scene_error(scene.file, path + "/name",
                                     "'" + obj.name + "' is already the name of " + other.path));
    if (obj.params.has("file")) {
      const auto file = (scene_dir / obj.params.string("file")).string();
      try {
        obj.mesh = read_stl(file, obj.params.number("scale"));
      } catch (const InputError& e) {
        throw InputError(
            scene_error(scene.file, path + "/file", std::string(e.what()) + " (" + obj.name + ")"));
      }
      if (obj.fluid) {
        const auto open = open_edge_count(obj.mesh);
        if (open > 0)
          throw InputError(scene_error(scene.file, path + "/file",
                                       file + " is not closed (" + std::to_string(open) +
                                           " edges not shared by exactly two triangles): fluid '" +
                                           obj.name + "' needs a closed surface"));
      }
    }
    bounding_box(obj, scene.dimension, scene.file);
    objects.push_back(std::move(obj));
  }
  bool any_fluid = false;
  for (const auto& o : objects) any_fluid |= o.fluid;
  if (!any_fluid)
    throw InputError(
        scene_error(scene.file, "/geometry",
                    "the scene has no fluid object (fluid_box, fluid_polygon or fluid_mesh)"));
  return objects;
}

double fluid_height(const std::vector<GeometryObject>& objects, int dimension) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& o : objects) {
    if (!o.fluid) continue;
    lo = std::min(lo, o.lo[dimension - 1]);
    hi = std::max(hi, o.hi[dimension - 1]);
  }
  return hi - lo;
}

double estimate_particle_count(const std::vector<GeometryObject>& objects, double dp, int dim,
                               int default_layers) {
  double total = 0;
  for (const auto& o : objects) {
    const double layers = o.params.has("layers") && o.params.integer("layers") > 0
                              ? double(o.params.integer("layers"))
                              : double(default_layers);
    double inner = 1, outer = 1;  // lattice points of the box, and of the box with its layers
    for (int d = 0; d < dim; ++d) {
      const double n = std::max(1.0, std::round((o.hi[d] - o.lo[d]) / dp));
      inner *= n;
      outer *= n + 2 * layers;
    }
    if (o.fluid || o.type == "wall_block") {
      total += inner;
    } else if (o.type == "wall_box") {
      total += outer - inner;
    } else if (o.type == "wall_polyline") {
      const auto& xy = o.params.vector("points");
      double length = 0;
      for (std::size_t k = 2; k + 1 < xy.size(); k += 2)
        length += std::hypot(xy[k] - xy[k - 2], xy[k + 1] - xy[k - 1]);
      if (o.params.boolean("closed") && xy.size() >= 4)
        length += std::hypot(xy[0] - xy[xy.size() - 2], xy[1] - xy[xy.size() - 1]);
      // A band of `layers` along the length, and a square of them at every joint.
      total +=
          length / dp * (layers + 1) + double(xy.size() / 2) * (2 * layers + 1) * (2 * layers + 1);
    } else if (o.type == "wall_mesh") {
      double area = 0;
      for (const auto& t : o.mesh) area += t.area();
      total += 2 * area / (dp * dp) * (layers + 1);
    }
  }
  return total;
}

namespace {

// The hydrostatic density of the fluid particles of objects with "hydrostatic": true in a
// scene of several rest densities: down each lattice column (bins of dp across the up
// axis), from p = rho_k g dp/2 at its top particle, p grows by g (rho_a + rho_b)/2 dz
// between neighbours a, b of the column (by g (rho_a + rho_b) dp/2 across a gap wider
// than 1.5 dp, as if it were empty), and rho = (rho_k/rho0) EOS^-1(p rho0/rho_k), the
// equation of state of phase k (docs/physics/sediment.md 8.1).
template <int D>
void layered_hydrostatic_density(const std::vector<GeometryObject>& objects,
                                 const std::vector<double>& object_density, const SceneConstants& c,
                                 const EquationOfState& eos, const std::vector<Vec<D>>& x,
                                 const std::vector<std::uint8_t>& kind,
                                 const std::vector<std::uint32_t>& group,
                                 std::vector<double>& rho) {
  const double dp = c.spacing;
  const double g = std::abs(c.gravity[D - 1]);
  Vec<D> lo = Vec<D>::Constant(INFINITY);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (kind[i] == kFluid) lo = lo.cwiseMin(x[i]);
  std::map<std::array<long, 2>, std::vector<std::uint32_t>> columns;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (kind[i] != kFluid) continue;
    std::array<long, 2> key{0, 0};
    for (int d = 0; d + 1 < D; ++d) key[d] = std::lround((x[i][d] - lo[d]) / dp);
    columns[key].push_back(static_cast<std::uint32_t>(i));
  }
  for (auto& [key, column] : columns) {
    std::sort(column.begin(), column.end(),
              [&](std::uint32_t a, std::uint32_t b) { return x[a][D - 1] > x[b][D - 1]; });
    double pressure = 0;
    for (std::size_t k = 0; k < column.size(); ++k) {
      const std::uint32_t i = column[k];
      const double rho_k = object_density[group[i]];
      if (k == 0) {
        pressure = rho_k * g * 0.5 * dp;
      } else {
        const std::uint32_t above = column[k - 1];
        const double dz = x[above][D - 1] - x[i][D - 1];
        const double mean = 0.5 * (object_density[group[above]] + rho_k);
        pressure += g * mean * (dz > 1.5 * dp ? dp : dz);
      }
      if (objects[group[i]].params.boolean("hydrostatic"))
        rho[i] = rho_k / c.density * eos.density_of(pressure * c.density / rho_k);
      else
        rho[i] = rho_k;
    }
  }
}

}  // namespace

template <int D>
void build_particles(const std::vector<GeometryObject>& objects, const SceneConstants& c,
                     const EquationOfState& eos, int default_layers, ParticleStore<D>& p) {
  const double dp = c.spacing;
  const double volume = std::pow(dp, D);
  const double g = std::abs(c.gravity[D - 1]);
  std::vector<Vec<D>> x, u;
  std::vector<double> rho;
  std::vector<std::uint8_t> kind;
  std::vector<std::uint32_t> group;
  // The rest density of each object's particles, and whether the scene has more than one.
  std::vector<double> object_density(objects.size(), c.density);
  bool layered = false;
  for (std::size_t k = 0; k < objects.size(); ++k)
    if (objects[k].fluid && objects[k].rest_density > 0) {
      object_density[k] = objects[k].rest_density;
      layered |= object_density[k] != c.density;
    }
  // Walls start at the hydrostatic density of the fluid column above them (the highest
  // fluid surface), so that walls whose density evolves start in equilibrium.
  double surface = -INFINITY;
  for (const auto& o : objects)
    if (o.fluid) surface = std::max(surface, o.hi[D - 1]);
  auto wall_density = [&](double z) {
    return z < surface ? eos.density_of(c.density * g * (surface - z)) : c.density;
  };
  auto add = [&](const Vec<D>& xi, const Vec<D>& ui, double r, std::uint8_t k, std::uint32_t obj) {
    x.push_back(xi);
    u.push_back(ui);
    rho.push_back(r);
    kind.push_back(k);
    group.push_back(obj);
  };
  for (std::uint32_t object = 0; object < objects.size(); ++object) {
    const auto& o = objects[object];
    Vec<D> lo, hi;
    for (int d = 0; d < D; ++d) lo[d] = o.lo[d], hi[d] = o.hi[d];
    const long layers = o.params.has("layers") && o.params.integer("layers") > 0
                            ? o.params.integer("layers")
                            : default_layers;
    if (o.fluid || o.type == "wall_block") {
      // Lattice over the bounding box, kept where inside the object.
      // Fluid: the rows at least 0.45 dp inside the box, so that none sits on a face when
      // the box is not a whole number of spacings (1 m at dp = 0.018333 m, the SPHERIC
      // tank at H/30, is 54.5: 55 rows put the last 0.05 dp from the side wall, whose
      // semi-analytic gamma then went wrong for that row and blew the run up at 2.09 s).
      std::array<long, 3> n{1, 1, 1};
      for (int d = 0; d < D; ++d) {
        const double spacings = (hi[d] - lo[d]) / dp;
        n[d] = o.fluid ? long(std::floor(spacings + 0.05)) : std::lround(spacings);
        if (o.type == "fluid_box" && std::abs(spacings - std::round(spacings)) > 0.05) {
          std::ostringstream os;
          os.precision(5);
          os << o.path << " ('" << o.name << "'): " << hi[d] - lo[d] << " m along "
             << "xyz"[d] << " is " << spacings << " spacings: " << n[d] << " rows fill "
             << n[d] * dp << " m of it, the last " << std::setprecision(2) << spacings - n[d] + 0.5
             << " dp from its max face (a spacing that divides " << std::setprecision(5)
             << hi[d] - lo[d] << " m fills it exactly)";
          log_warning(os.str());
        }
      }
      if (n[0] * n[1] * n[2] <= 0)
        throw InputError(o.path + ": object '" + o.name + "' is smaller than one spacing");
      Vec<D> v = Vec<D>::Zero();
      const auto& vel = o.fluid ? o.params.vector("velocity") : std::vector<double>{};
      if (!vel.empty()) {
        if (static_cast<int>(vel.size()) != D)
          throw InputError(o.path + "/velocity: expected " + std::to_string(D) + " numbers");
        for (int d = 0; d < D; ++d) v[d] = vel[d];
      }
      const bool hydrostatic = o.fluid && o.params.boolean("hydrostatic");
      const double jitter = o.type == "fluid_box" ? o.params.number("jitter") * dp : 0.0;
      std::mt19937_64 random(o.type == "fluid_box" ? o.params.integer("seed") : 1);
      std::uniform_real_distribution<double> uniform(-1.0, 1.0);
      const std::size_t before = x.size();
      const Eigen::Matrix<double, D, D> turn = block_rotation<D>(o);
      const bool turned = !turn.isIdentity(0);
      const Vec<D> centre = block_centre<D>(o);
      for (long kz = 0; kz < n[2]; ++kz)
        for (long ky = 0; ky < n[1]; ++ky)
          for (long kx = 0; kx < n[0]; ++kx) {
            const std::array<long, 3> idx{kx, ky, kz};
            Vec<D> xi;
            for (int d = 0; d < D; ++d) xi[d] = lo[d] + (idx[d] + 0.5) * dp;
            if (jitter > 0)
              for (int d = 0; d < D; ++d) xi[d] += jitter * uniform(random);
            if (o.type == "fluid_polygon" &&
                !inside_polygon(o.params.vector("points"), xi[0], xi[1]))
              continue;
            if (o.type == "fluid_mesh" &&
                !inside_mesh(o.mesh, Eigen::Vector3d(xi[0], xi[1], xi[D - 1])))
              continue;
            if (!o.fluid) {
              if (turned) xi = centre + turn * (xi - centre);
              add(xi, Vec<D>::Zero(), wall_density(xi[D - 1]), kWall, object);
            } else {
              const double depth = hi[D - 1] - xi[D - 1];
              add(xi, v, hydrostatic ? eos.density_of(c.density * g * depth) : c.density, kFluid,
                  object);
            }
          }
      if (x.size() == before)
        throw InputError(o.path + ": object '" + o.name + "' contains no lattice point");
    } else if (o.type == "wall_box") {
      const bool open_top = o.params.boolean("open_top");
      std::array<long, 3> n0{0, 0, 0}, n1{1, 1, 1};
      for (int d = 0; d < D; ++d) {
        n0[d] = -layers;
        n1[d] = std::lround((hi[d] - lo[d]) / dp) + layers;
        if (d == D - 1 && open_top) n1[d] -= layers;
      }
      for (long kz = n0[2]; kz < n1[2]; ++kz)
        for (long ky = n0[1]; ky < n1[1]; ++ky)
          for (long kx = n0[0]; kx < n1[0]; ++kx) {
            const std::array<long, 3> idx{kx, ky, kz};
            Vec<D> xi;
            bool inside = true;
            for (int d = 0; d < D; ++d) {
              xi[d] = lo[d] + (idx[d] + 0.5) * dp;
              inside = inside && xi[d] > lo[d] && xi[d] < hi[d];
            }
            if (!inside) add(xi, Vec<D>::Zero(), wall_density(xi[D - 1]), kWall, object);
          }
    } else if (o.type == "wall_polyline") {
      // Wall particles on the world lattice (i + 1/2) dp: the points within layers x dp
      // of the polyline on its wall side. The side of a point is that of the nearest
      // segment's normal, or at a joint that of the bisector of the two normals, so
      // corners are filled; points nearest to an open end are left out.
      const auto& xy = o.params.vector("points");
      const std::size_t np = xy.size() / 2;
      const bool closed = o.params.boolean("closed");
      const std::size_t segments = closed ? np : np - 1;
      const double side = o.params.string("fluid_side") == "left" ? 1.0 : -1.0;
      std::vector<Eigen::Vector2d> a(segments), b(segments), normal(segments);
      for (std::size_t s = 0; s < segments; ++s) {
        const std::size_t e = (s + 1) % np;
        a[s] = Eigen::Vector2d(xy[2 * s], xy[2 * s + 1]);
        b[s] = Eigen::Vector2d(xy[2 * e], xy[2 * e + 1]);
        const Eigen::Vector2d t = (b[s] - a[s]).normalized();
        normal[s] = side * Eigen::Vector2d(-t[1], t[0]);  // into the fluid
      }
      const double reach = layers * dp;
      const long i0 = std::lround(std::floor((lo[0] - reach) / dp)),
                 i1 = std::lround(std::ceil((hi[0] + reach) / dp));
      const long j0 = std::lround(std::floor((lo[1] - reach) / dp)),
                 j1 = std::lround(std::ceil((hi[1] + reach) / dp));
      for (long j = j0; j <= j1; ++j)
        for (long i = i0; i <= i1; ++i) {
          const Eigen::Vector2d q((i + 0.5) * dp, (j + 0.5) * dp);
          double best = INFINITY, t_best = 0;
          std::size_t s_best = 0;
          for (std::size_t s = 0; s < segments; ++s) {
            const Eigen::Vector2d ab = b[s] - a[s];
            const double t = std::clamp((q - a[s]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
            const double d = (q - (a[s] + t * ab)).norm();
            if (d < best - 1e-12 * dp) best = d, t_best = t, s_best = s;
          }
          if (best > reach || best < 1e-9 * dp) continue;
          Eigen::Vector2d n = normal[s_best];
          if (t_best <= 0 || t_best >= 1) {  // nearest point is a vertex
            const bool start = t_best <= 0;
            if (!closed && ((start && s_best == 0) || (!start && s_best == segments - 1))) continue;
            const std::size_t other =
                start ? (s_best + segments - 1) % segments : (s_best + 1) % segments;
            n = normal[s_best] + normal[other];
          }
          const Eigen::Vector2d foot = a[s_best] + t_best * (b[s_best] - a[s_best]);
          if ((q - foot).dot(n) >= 0) continue;  // fluid side
          Vec<D> xi = Vec<D>::Zero();
          xi[0] = q[0], xi[1] = q[1];
          add(xi, Vec<D>::Zero(), wall_density(xi[D - 1]), kWall, object);
        }
    } else if (o.type == "wall_mesh") {
      // Wall particles on the world lattice (i + 1/2) dp within layers x dp of the
      // surface, on its wall side: for a closed mesh, outside it when the fluid is
      // inside (a tank) and inside it otherwise (an obstacle); for an open mesh, behind
      // the nearest triangle's normal. Corners and edges are filled.
      const bool fluid_inside = o.params.string("fluid_side") == "inside";
      const bool closed = open_edge_count(o.mesh) == 0;
      const double reach = layers * dp;
      std::array<long, 3> n0{}, n1{};
      for (int d = 0; d < 3; ++d) {
        n0[d] = std::lround(std::floor((o.lo[d] - reach) / dp));
        n1[d] = std::lround(std::ceil((o.hi[d] + reach) / dp));
      }
      for (long kz = n0[2]; kz <= n1[2]; ++kz)
        for (long ky = n0[1]; ky <= n1[1]; ++ky)
          for (long kx = n0[0]; kx <= n1[0]; ++kx) {
            const Eigen::Vector3d q((kx + 0.5) * dp, (ky + 0.5) * dp, (kz + 0.5) * dp);
            double best = INFINITY;
            std::size_t nearest = 0;
            for (std::size_t t = 0; t < o.mesh.size(); ++t) {
              const double d = (q - closest_point(o.mesh[t], q)).squaredNorm();
              if (d < best) best = d, nearest = t;
            }
            if (best > reach * reach || best < 1e-18 * dp * dp) continue;
            const bool wall_side =
                closed ? inside_mesh(o.mesh, q) != fluid_inside
                       : (q - closest_point(o.mesh[nearest], q)).dot(o.mesh[nearest].normal()) *
                                 (fluid_inside ? 1 : -1) >
                             0;
            if (!wall_side) continue;
            Vec<D> xi;
            for (int d = 0; d < D; ++d) xi[d] = q[d];
            add(xi, Vec<D>::Zero(), wall_density(xi[D - 1]), kWall, object);
          }
    }
  }
  // Fluid overlapping a wall: a fluid particle within dp/2 of a wall particle. A
  // wall_block with displaces_fluid takes the place of the fluid it overlaps.
  {
    Vec<D> lo = x[0], hi = x[0];
    for (const auto& xi : x) lo = lo.cwiseMin(xi), hi = hi.cwiseMax(xi);
    CellLinkedList<D> cells;
    cells.configure(lo, hi + Vec<D>::Constant(dp), dp);
    cells.build(x);
    const double r2 = 0.25 * dp * dp * (1 - 1e-9);
    // A displacing block takes the fluid closer than dp to its particles: on a lattice
    // aligned with the fluid's that is the fluid on its own points, and a turned block
    // leaves a gap of less than dp rather than fluid pressed against it.
    const double displaced_r2 = dp * dp * (1 - 1e-9);
    std::vector<char> displaced(x.size(), 0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (kind[i] != kFluid) continue;
      cells.for_each_candidate(x[i], [&](std::uint32_t j) {
        if (kind[j] != kWall) return;
        const auto& wall = objects[group[j]];
        const double d2 = (x[i] - x[j]).squaredNorm();
        if (wall.type == "wall_block" && wall.params.boolean("displaces_fluid")) {
          if (d2 < displaced_r2) displaced[i] = 1;
          return;
        }
        if (d2 >= r2) return;
        std::ostringstream os;
        os << objects[group[i]].path << ": fluid '" << objects[group[i]].name << "' overlaps wall '"
           << objects[group[j]].name << "' (" << objects[group[j]].path
           << "): particles closer than dp/2 near (";
        for (int d = 0; d < D; ++d) os << (d ? ", " : "") << x[i][d];
        os << ")";
        if (wall.type == "wall_block")
          os << "; a wall_block with \"displaces_fluid\": true takes the place of the fluid";
        throw InputError(os.str());
      });
    }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (displaced[i]) continue;
      x[kept] = x[i], u[kept] = u[i], rho[kept] = rho[i], kind[kept] = kind[i];
      group[kept] = group[i];
      ++kept;
    }
    x.resize(kept), u.resize(kept), rho.resize(kept), kind.resize(kept), group.resize(kept);
  }
  if (layered) layered_hydrostatic_density<D>(objects, object_density, c, eos, x, kind, group, rho);
  p.resize(x.size());
  auto px = p.position();
  auto pu = p.velocity();
  auto pr = p.density();
  auto pm = p.mass();
  auto pk = p.kind();
  auto pid = p.id();
  for (std::size_t i = 0; i < x.size(); ++i) {
    px[i] = x[i];
    pu[i] = u[i];
    pr[i] = rho[i];
    pm[i] = object_density[group[i]] * volume;
    pk[i] = kind[i];
    pid[i] = i;
    p.group()[i] = group[i];
  }
  if (layered) {
    const auto r0 = p.scalar(p.add_scalar(kRestDensityField, "core", c.density));
    for (std::size_t i = 0; i < x.size(); ++i) r0[i] = object_density[group[i]];
  }
}

template void build_particles<2>(const std::vector<GeometryObject>&, const SceneConstants&,
                                 const EquationOfState&, int, ParticleStore<2>&);
template void build_particles<3>(const std::vector<GeometryObject>&, const SceneConstants&,
                                 const EquationOfState&, int, ParticleStore<3>&);

}  // namespace flumen
