// Geometry input: STL meshes (ASCII/binary), polygons, polylines, and their errors.
#include <gtest/gtest.h>

#include <cstring>

#include "flumen/simulation.hpp"
#include "test_support.hpp"

namespace flumen {
namespace {

using V3 = std::array<double, 3>;

// The 12 triangles of an axis-aligned box, counter-clockwise seen from outside.
std::vector<std::array<V3, 3>> box_triangles(V3 lo, V3 hi) {
  auto p = [&](int i, int j, int k) {
    return V3{i ? hi[0] : lo[0], j ? hi[1] : lo[1], k ? hi[2] : lo[2]};
  };
  const int quads[6][4][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}},   // z = lo
                              {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},   // z = hi
                              {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}},   // y = lo
                              {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},   // y = hi
                              {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}},   // x = lo
                              {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}};  // x = hi
  std::vector<std::array<V3, 3>> t;
  for (const auto& q : quads) {
    auto v = [&](int c) { return p(q[c][0], q[c][1], q[c][2]); };
    t.push_back({v(0), v(1), v(2)});
    t.push_back({v(0), v(2), v(3)});
  }
  return t;
}

void write_stl(const std::string& path, const std::vector<std::array<V3, 3>>& tris, bool binary) {
  std::ofstream out(path, std::ios::binary);
  if (!binary) {
    out << "solid test\n";
    for (const auto& t : tris) {
      out << " facet normal 0 0 0\n  outer loop\n";
      for (const auto& v : t) out << "   vertex " << v[0] << " " << v[1] << " " << v[2] << "\n";
      out << "  endloop\n endfacet\n";
    }
    out << "endsolid test\n";
    return;
  }
  char header[80] = {};
  out.write(header, 80);
  const std::uint32_t n = static_cast<std::uint32_t>(tris.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    float f[12] = {};
    for (int v = 0; v < 3; ++v)
      for (int d = 0; d < 3; ++d) f[3 + 3 * v + d] = static_cast<float>(t[v][d]);
    out.write(reinterpret_cast<const char*>(f), sizeof f);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

nlohmann::json scene3d(nlohmann::json geometry) {
  return {{"dimension", 3},
          {"discretisation", {{"spacing", 0.05}}},
          {"domain", {{"min", {-0.5, -0.5, -0.5}}, {"max", {1.0, 1.0, 1.0}}}},
          {"geometry", geometry},
          {"kernel", {{"type", "kernel.cubic_spline"}}},
          {"eos", {{"type", "eos.tait"}}},
          {"integrator", {{"type", "integrator.symplectic"}}},
          {"run", {{"end_time", 0.1}}}};
}

std::pair<std::size_t, std::size_t> counts(const nlohmann::json& json) {
  test::SceneFile scene(json);
  PluginCatalog catalog({FLUMEN_PLUGIN_BUILD_DIR});
  const auto plan = Simulation::create(load_scene(scene.path), catalog)->plan();
  return {plan.fluid_particles, plan.wall_particles};
}

TEST(Geometry, MeshesGiveTheSameParticlesAsBoxes) {
  // Given a water cube and a closed tank as STL files (one ASCII, one binary),
  test::TempDir dir;
  write_stl(dir.file("water.stl"), box_triangles({0, 0, 0}, {0.2, 0.2, 0.2}), false);
  write_stl(dir.file("tank.stl"), box_triangles({0, 0, 0}, {0.4, 0.4, 0.4}), true);
  const auto meshes =
      scene3d({{{"type", "fluid_mesh"}, {"file", dir.file("water.stl")}},
               {{"type", "wall_mesh"}, {"file", dir.file("tank.stl")}, {"fluid_side", "inside"}}});
  const auto boxes = scene3d(
      {{{"type", "fluid_box"}, {"min", {0, 0, 0}}, {"max", {0.2, 0.2, 0.2}}},
       {{"type", "wall_box"}, {"min", {0, 0, 0}}, {"max", {0.4, 0.4, 0.4}}, {"open_top", false}}});
  // Then both give 4^3 fluid particles; the box tank has (8 + 2 x 3)^3 - 8^3 wall particles
  // (3 layers, square corners) and the mesh tank the lattice points outside the box within
  // 3 dp of it (rounded corners, which still cover every fluid particle's support).
  const auto [fm, wm] = counts(meshes);
  const auto [fb, wb] = counts(boxes);
  EXPECT_EQ(fm, 64u);
  EXPECT_EQ(fb, 64u);
  EXPECT_EQ(wb, 14u * 14 * 14 - 8 * 8 * 8);
  std::size_t expected = 0;
  const double dp = 0.05;
  for (int i = -4; i < 12; ++i)
    for (int j = -4; j < 12; ++j)
      for (int k = -4; k < 12; ++k) {
        double d2 = 0;
        for (double c : {(i + 0.5) * dp, (j + 0.5) * dp, (k + 0.5) * dp}) {
          const double out = c < 0 ? -c : (c > 0.4 ? c - 0.4 : 0.0);
          d2 += out * out;
        }
        expected += d2 > 0 && d2 <= 9 * dp * dp * (1 + 1e-12);
      }
  EXPECT_EQ(wm, expected);
}

TEST(Geometry, PolygonFillMatchesItsArea) {
  // A right triangle with legs 1 m: about area / dp^2 = 0.5 / 0.02^2 = 1250 particles.
  const nlohmann::json scene = {
      {"dimension", 2},
      {"discretisation", {{"spacing", 0.02}}},
      {"domain", {{"min", {-1, -1}}, {"max", {2, 2}}}},
      {"geometry", {{{"type", "fluid_polygon"}, {"points", {0, 0, 1, 0, 0, 1}}}}},
      {"kernel", {{"type", "kernel.cubic_spline"}}},
      {"eos", {{"type", "eos.tait"}}},
      {"integrator", {{"type", "integrator.symplectic"}}},
      {"run", {{"end_time", 0.1}}}};
  const auto [fluid, wall] = counts(scene);
  EXPECT_NEAR(static_cast<double>(fluid), 1250.0, 0.03 * 1250);
  EXPECT_EQ(wall, 0u);
}

TEST(Geometry, FluidRowsStayHalfASpacingInsideABoxThatIsNotWholeSpacings) {
  // Given a fluid box 1 m x 0.5 m in a tank of the same size, at dp = 1/54.5 m (54.5 x
  // 27.25 spacings: the SPHERIC tank's width at H/30 is 54.5 spacings too),
  const double dp = 1.0 / 54.5;
  const nlohmann::json scene = {
      {"dimension", 2},
      {"discretisation", {{"spacing", dp}}},
      {"domain", {{"min", {-0.2, -0.2}}, {"max", {1.2, 1.0}}}},
      {"geometry",
       {{{"type", "fluid_box"}, {"name", "water"}, {"min", {0, 0}}, {"max", {1.0, 0.5}}},
        {{"type", "wall_box"}, {"min", {0, 0}}, {"max", {1.0, 0.8}}, {"open_top", true}}}},
      {"kernel", {{"type", "kernel.cubic_spline"}}},
      {"eos", {{"type", "eos.tait"}}},
      {"integrator", {{"type", "integrator.symplectic"}}},
      {"run", {{"end_time", 0.1}}}};
  // then it holds 54 x 27 rows, every one at least 0.45 dp inside the box (55 columns put
  // the last 0.05 dp from the wall x = 1 m),
  EXPECT_EQ(counts(scene).first, 54u * 27);
  // and the log says that the box is not a whole number of spacings along x and y.
  test::SceneFile file(scene);
  const auto r = test::run_flumen("plan " + file.path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("/geometry/0 ('water'): 1 m along x is 54.5 spacings: 54 rows fill "
                          "0.99083 m of it, the last 1 dp from its max face"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("0.5 m along y is 27.25 spacings: 27 rows"), std::string::npos)
      << r.output;
}

void expect_plan_error(const nlohmann::json& json, const std::string& fragment) {
  test::SceneFile scene(json);
  const auto r = test::run_flumen("plan " + scene.path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << "expected '" << fragment << "' in:\n"
                                                        << r.output;
}

TEST(Geometry, OpenMeshForFluidIsAnError) {
  test::TempDir dir;
  auto tris = box_triangles({0, 0, 0}, {0.2, 0.2, 0.2});
  tris.pop_back();
  write_stl(dir.file("open.stl"), tris, false);
  expect_plan_error(
      scene3d({{{"type", "fluid_mesh"}, {"name", "water"}, {"file", dir.file("open.stl")}}}),
      "/geometry/0/file: " + dir.file("open.stl") +
          " is not closed (3 edges not shared by exactly two "
          "triangles): fluid 'water' needs a closed surface");
}

TEST(Geometry, DegenerateTriangleIsAnError) {
  test::TempDir dir;
  auto tris = box_triangles({0, 0, 0}, {0.2, 0.2, 0.2});
  tris.push_back({V3{0, 0, 0}, V3{0.1, 0, 0}, V3{0.2, 0, 0}});
  write_stl(dir.file("bad.stl"), tris, true);
  expect_plan_error(
      scene3d({{{"type", "wall_mesh"}, {"name", "tank"}, {"file", dir.file("bad.stl")}},
               {{"type", "fluid_box"}, {"min", {0.3, 0.3, 0.3}}, {"max", {0.4, 0.4, 0.4}}}}),
      "/geometry/0/file: " + dir.file("bad.stl") + ": triangle 12 is degenerate");
}

TEST(Geometry, FluidOverlappingAWallIsAnError) {
  expect_plan_error(
      scene3d(
          {{{"type", "fluid_box"}, {"name", "water"}, {"min", {0, 0, 0}}, {"max", {0.3, 0.2, 0.2}}},
           {{"type", "wall_block"},
            {"name", "block"},
            {"min", {0.2, 0, 0}},
            {"max", {0.4, 0.2, 0.2}}}}),
      "/geometry/0: fluid 'water' overlaps wall 'block' (/geometry/1)");
}

TEST(Geometry, MissingStlFileNamesTheObject) {
  expect_plan_error(
      scene3d({{{"type", "fluid_mesh"}, {"name", "water"}, {"file", "/nonexistent.stl"}}}),
      "/geometry/0/file: /nonexistent.stl: cannot open STL file (water)");
}

}  // namespace
}  // namespace flumen
