// Lattice generation of fluid blocks and tanks.
#include "geometry.hpp"

#include <cmath>

#include "flumen/error.hpp"

namespace flumen {

std::vector<GeometryObject> parse_geometry(const Scene& scene) {
  std::vector<GeometryObject> objects;
  const auto& g = scene.root.at("geometry");
  for (std::size_t k = 0; k < g.size(); ++k) {
    const std::string path = "/geometry/" + std::to_string(k);
    const auto& o = g[k];
    if (!o.is_object() || !o.contains("type") || !o.at("type").is_string())
      throw InputError(
          scene_error(scene.file, path,
                      "expected an object with a \"type\": fluid_box, wall_box or wall_block"));
    const std::string type = o.at("type").get<std::string>();
    const Schema* schema = nullptr;
    if (type == "fluid_box") schema = &fluid_box_schema();
    if (type == "wall_box") schema = &wall_box_schema();
    if (type == "wall_block") schema = &wall_block_schema();
    if (!schema)
      throw InputError(scene_error(
          scene.file, path + "/type",
          "unknown geometry type '" + type + "'; known: fluid_box, wall_box, wall_block"));
    GeometryObject obj{type, path, "",
                       validate_parameters(*schema, o, scene.file, path, type, scene.dimension)};
    obj.name = obj.params.string("name").empty() ? type + "_" + std::to_string(k)
                                                 : obj.params.string("name");
    for (const auto& other : objects)
      if (other.name == obj.name)
        throw InputError(scene_error(scene.file, path + "/name",
                                     "'" + obj.name + "' is already the name of " + other.path));
    const auto& lo = obj.params.vector("min");
    const auto& hi = obj.params.vector("max");
    for (int d = 0; d < scene.dimension; ++d)
      if (!(hi[d] > lo[d]))
        throw InputError(
            scene_error(scene.file, path + "/max",
                        "max must exceed min along every axis (axis " + std::to_string(d) + ")"));
    objects.push_back(std::move(obj));
  }
  bool any_fluid = false;
  for (const auto& o : objects) any_fluid |= o.type == "fluid_box";
  if (!any_fluid)
    throw InputError(scene_error(scene.file, "/geometry", "the scene has no fluid_box"));
  return objects;
}

double fluid_height(const std::vector<GeometryObject>& objects, int dimension) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& o : objects) {
    if (o.type != "fluid_box") continue;
    lo = std::min(lo, o.params.vector("min")[dimension - 1]);
    hi = std::max(hi, o.params.vector("max")[dimension - 1]);
  }
  return hi - lo;
}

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
  // Walls start at the hydrostatic density of the fluid column above them (the highest
  // fluid surface), so that walls whose density evolves start in equilibrium.
  double surface = -INFINITY;
  for (const auto& o : objects)
    if (o.type == "fluid_box") surface = std::max(surface, o.params.vector("max")[D - 1]);
  auto wall_density = [&](double z) {
    return z < surface ? eos.density_of(c.density * g * (surface - z)) : c.density;
  };
  for (std::uint32_t object = 0; object < objects.size(); ++object) {
    const auto& o = objects[object];
    Vec<D> lo, hi;
    for (int d = 0; d < D; ++d)
      lo[d] = o.params.vector("min")[d], hi[d] = o.params.vector("max")[d];
    if (o.type == "fluid_box" || o.type == "wall_block") {
      const bool fluid = o.type == "fluid_box";
      std::array<long, 3> n{1, 1, 1};
      for (int d = 0; d < D; ++d) n[d] = std::lround((hi[d] - lo[d]) / dp);
      if (n[0] * n[1] * n[2] <= 0)
        throw InputError(o.path + ": fluid box is smaller than one spacing");
      Vec<D> v = Vec<D>::Zero();
      const auto& vel = fluid ? o.params.vector("velocity") : std::vector<double>{};
      if (!vel.empty()) {
        if (static_cast<int>(vel.size()) != D)
          throw InputError(o.path + "/velocity: expected " + std::to_string(D) + " numbers");
        for (int d = 0; d < D; ++d) v[d] = vel[d];
      }
      const double top = hi[D - 1];
      for (long kz = 0; kz < n[2]; ++kz)
        for (long ky = 0; ky < n[1]; ++ky)
          for (long kx = 0; kx < n[0]; ++kx) {
            const std::array<long, 3> idx{kx, ky, kz};
            Vec<D> xi;
            for (int d = 0; d < D; ++d) xi[d] = lo[d] + (idx[d] + 0.5) * dp;
            x.push_back(xi);
            u.push_back(v);
            const double depth = top - xi[D - 1];
            rho.push_back(fluid ? (o.params.boolean("hydrostatic")
                                       ? eos.density_of(c.density * g * depth)
                                       : c.density)
                                : wall_density(xi[D - 1]));
            kind.push_back(fluid ? kFluid : kWall);
            group.push_back(object);
          }
    } else {
      const long layers =
          o.params.integer("layers") > 0 ? o.params.integer("layers") : default_layers;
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
            if (inside) continue;
            x.push_back(xi);
            u.push_back(Vec<D>::Zero());
            rho.push_back(wall_density(xi[D - 1]));
            kind.push_back(kWall);
            group.push_back(object);
          }
    }
  }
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
    pm[i] = c.density * volume;
    pk[i] = kind[i];
    pid[i] = i;
    p.group()[i] = group[i];
  }
}

template void build_particles<2>(const std::vector<GeometryObject>&, const SceneConstants&,
                                 const EquationOfState&, int, ParticleStore<2>&);
template void build_particles<3>(const std::vector<GeometryObject>&, const SceneConstants&,
                                 const EquationOfState&, int, ParticleStore<3>&);

}  // namespace flumen
