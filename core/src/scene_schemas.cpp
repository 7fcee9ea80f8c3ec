// The schemas of the scene's own sections (fluid, discretisation, domain, geometry
// objects, output, run), with units, ranges and one line of documentation per key.
#include "flumen/scene.hpp"

namespace flumen {

const Schema& fluid_schema() {
  static const Schema s = {
      number("density", 1000, "kg/m^3", "reference density rho0", 1, 1e5),
      vector("gravity", {}, "m/s^2",
             "gravitational acceleration; default (0, -9.81) in 2D, (0, 0, -9.81) in 3D"),
      number("expected_speed", 0, "m/s",
             "largest flow speed expected, for the sound-speed check; 0: sqrt(2 g H)", 0, 1e4),
  };
  return s;
}

const Schema& discretisation_schema() {
  static const Schema s = {
      required(number("spacing", 0, "m", "initial particle spacing dp", 1e-9, 1e6)),
      number("smoothing_ratio", 1.3, "-", "h/dp, smoothing length over spacing", 0.5, 4.0),
      number(
          "neighbour_skin", 0.2, "-",
          "Verlet skin of the neighbour list, in units of h; the list is rebuilt when a particle "
          "has moved skin/2; 0: rebuild at every rate evaluation",
          0, 2.0),
      choice("kernel_values", "stored", {"stored", "computed"},
             "stored: the neighbour list keeps W and F of each pair (20 bytes a pair with j), "
             "renewed with the list; computed: it keeps only j (4 bytes a pair) and each pair "
             "stage computes W and F from r, a kernel evaluation per pair per stage (same "
             "results; less memory, for large 3D runs)"),
  };
  return s;
}

const Schema& domain_schema() {
  static const Schema s = {
      required(
          vector("min", {}, "m", "lower corner of the domain; particles leaving it stop the run")),
      required(vector("max", {}, "m", "upper corner of the domain")),
      text("periodic", "",
           "axes along which the domain is periodic, e.g. \"x\" or \"xz\": particles leaving "
           "at max re-enter at min, neighbours are found across; the period is max - min (at "
           "least 3 kernel supports)"),
  };
  return s;
}

namespace {
// The keys every fluid object has besides its shape: its phase and rest density.
ParameterSpec phase_spec() {
  return choice("phase", "water", {"water", "sediment"},
                "water, or sediment: a saturated sediment-water mixture, moved by the scene's "
                "component of kind sediment (sediment.mohr_coulomb; docs/physics/sediment.md)");
}
ParameterSpec rest_density_spec() {
  return number("density", 0, "kg/m^3",
                "rest density of this object's particles (a sediment: the saturated mixture, "
                "rho_s (1 - n) + rho_w n); 0: the scene's fluid.density",
                0, 1e5);
}
}  // namespace

const Schema& fluid_box_schema() {
  static const Schema s = {
      text("name", "", "name of the object, for motions and probes (default: fluid_box_<index>)"),
      required(vector("min", {}, "m", "lower corner of the fluid block")),
      required(vector("max", {}, "m", "upper corner; particles sit at (i + 1/2) dp from min")),
      boolean("hydrostatic", true, "initialise density hydrostatically from the block's top"),
      vector("velocity", {}, "m/s", "initial velocity (default zero)"),
      number("jitter", 0, "-",
             "random displacement of each lattice point, uniform in +-jitter dp per coordinate "
             "(a disordered particle set; stays in the point's cell)",
             0, 0.5),
      integer("seed", 1, "seed of the jitter's random numbers (mt19937_64)", 0, 1000000000),
      phase_spec(),
      rest_density_spec(),
  };
  return s;
}

const Schema& wall_box_schema() {
  static const Schema s = {
      text("name", "", "name of the object, for motions and probes (default: wall_box_<index>)"),
      required(vector("min", {}, "m", "lower corner of the inner (fluid-side) face of the tank")),
      required(vector("max", {}, "m", "upper corner of the inner face")),
      integer("layers", 0, "wall particle layers; 0: enough to cover the kernel support", 0, 20),
      boolean("open_top", true, "leave the top face open"),
  };
  return s;
}

const Schema& wall_block_schema() {
  static const Schema s = {
      text("name", "", "name of the object, for motions and probes (default: wall_block_<index>)"),
      required(vector("min", {}, "m", "lower corner of the solid block")),
      required(
          vector("max", {}, "m", "upper corner; wall particles fill it at (i + 1/2) dp from min")),
      number("angle", 0, "deg",
             "turn of the block about its centre (min + max)/2: counter-clockwise in 2D, about "
             "`axis` in 3D (e.g. a body released tilted)",
             -360, 360),
      vector("axis", {0, 1, 0}, "-", "3D: the axis of `angle` (default y)", 3),
      boolean("displaces_fluid", false,
              "fluid particles closer than dp to its particles are left out (a floating body "
              "placed in the water); false: fluid within dp/2 of it is "
              "an error"),
  };
  return s;
}

const Schema& fluid_polygon_schema() {
  static const Schema s = {
      text("name", "", "name of the object (default: fluid_polygon_<index>)"),
      required(vector("points", {}, "m",
                      "closed polygon x0, y0, x1, y1, ... (2D); lattice points inside are fluid",
                      0)),
      boolean("hydrostatic", true, "initialise density hydrostatically from the polygon's top"),
      vector("velocity", {}, "m/s", "initial velocity (default zero)"),
      phase_spec(),
      rest_density_spec(),
  };
  return s;
}

const Schema& wall_polyline_schema() {
  static const Schema s = {
      text("name", "", "name of the object (default: wall_polyline_<index>)"),
      required(vector("points", {}, "m",
                      "polyline x0, y0, x1, y1, ... (2D): the wall's fluid-side face", 0)),
      boolean("closed", false, "join the last point to the first"),
      choice("fluid_side", "left", {"left", "right"},
             "side of the fluid, looking along the polyline; wall layers go to the other side"),
      integer("layers", 0, "wall particle layers; 0: enough to cover the kernel support", 0, 20),
  };
  return s;
}

const Schema& fluid_mesh_schema() {
  static const Schema s = {
      text("name", "", "name of the object (default: fluid_mesh_<index>)"),
      required(text("file", "",
                    "STL file (ASCII or binary) of a closed surface, relative to the scene")),
      number("scale", 1, "-", "factor applied to the STL coordinates", 1e-9, 1e9),
      boolean("hydrostatic", true, "initialise density hydrostatically from the mesh's top"),
      vector("velocity", {}, "m/s", "initial velocity (default zero)"),
      phase_spec(),
      rest_density_spec(),
  };
  return s;
}

const Schema& wall_mesh_schema() {
  static const Schema s = {
      text("name", "", "name of the object (default: wall_mesh_<index>)"),
      required(text(
          "file", "",
          "STL file (ASCII or binary) of the wall's fluid-side surface, relative to the scene")),
      number("scale", 1, "-", "factor applied to the STL coordinates", 1e-9, 1e9),
      choice("fluid_side", "inside", {"inside", "outside"},
             "inside: fluid on the side opposite to the triangles' (counter-clockwise) normals, "
             "as in a tank; outside: an obstacle in the fluid"),
      integer("layers", 0, "wall particle layers; 0: enough to cover the kernel support", 0, 20),
  };
  return s;
}

const Schema& output_schema() {
  static const Schema s = {
      number("frame_interval", 0.02, "s", "simulated time between VTK frames; 0: no frames", 0,
             1e9),
      boolean("probes", true, "write probe CSV files"),
  };
  return s;
}

const Schema& run_schema() {
  static const Schema s = {
      required(number("end_time", 0, "s", "simulated time to reach", 0, 1e9)),
      integer("max_steps", 0, "stop after this many steps; 0: no limit", 0, 1000000000L),
      integer("reorder_interval", 1,
              "reorder particles by cell at most every this many steps (and only when the "
              "neighbour list is rebuilt)",
              1, 1000000),
      number("progress_interval", 2, "s", "wall-clock seconds between progress lines", 0, 1e6),
  };
  return s;
}

}  // namespace flumen
