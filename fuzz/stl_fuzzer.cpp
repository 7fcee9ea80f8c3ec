// Fuzz target: the bytes of an STL file (binary or ASCII) through the reader and the
// mesh checks a wall_mesh or fluid_mesh runs (open edges, point in mesh). Bad input must
// end in an InputError; any other exception, a crash, a hang or a leak is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "flumen/error.hpp"
#include "stl_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace flumen;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const auto mesh = parse_stl(bytes, "fuzz.stl");
    if (mesh.size() <= 4096) {  // the quadratic checks on small meshes only
      (void)open_edge_count(mesh);
      (void)inside_mesh(mesh, Eigen::Vector3d(0.1, 0.2, 0.3));
    }
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
