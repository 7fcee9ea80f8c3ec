// Neighbour pairs of every particle with cached kernel values and gradient factors.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace flumen {

class Kernel;

// Compressed rows: the neighbours j of particle i are j[offset[i] .. offset[i+1]),
// excluding i itself, with w = W(r_ij) and f = F_ij = (1/r) dW/dr (grad_i W_ij = f x_ij).
// In a periodic domain a pair may join i to a periodic image of j: image[k] codes it
// and x_ij = x_i - x_j + shift[image[k]]; stages take x_ij from displacement().
// Stages read w and f through KernelRow (flumen/kernel_row.hpp): a list may keep only
// its pairs (computed_kernel_values), and then w and f are empty.
struct NeighbourList {
  static constexpr std::uint8_t kSameImage = 13;  // (0, 0, 0) of the 3^3 image offsets
  std::vector<std::uint32_t> offset;              // size n + 1
  std::vector<std::uint32_t> j;
  std::vector<double> w;
  std::vector<double> f;
  std::vector<std::uint8_t> image;  // per pair; empty when no axis is periodic
  std::array<std::array<double, 3>, 27> shift{};
  // Once an integrator keeps the geometry over sub-steps (dual time stepping): x_ij of
  // every pair (the first pair_count() * D values) as of the last renewal of w and f;
  // else empty.
  std::vector<double> frozen;
  // The positions of the last renewal of w, f and frozen (dimension values a particle):
  // what they were computed from, while the particles move on within a step.
  std::vector<double> positions;
  int dimension = 0;
  // discretisation.kernel_values "computed": w and f are not stored (4 bytes a pair
  // instead of 20); KernelRow computes them from positions with this kernel at this h.
  bool computed_kernel_values = false;
  const Kernel* kernel = nullptr;
  double h = 0;

  std::size_t begin(std::size_t i) const { return offset[i]; }
  std::size_t end(std::size_t i) const { return offset[i + 1]; }
  std::size_t pair_count() const { return offset.empty() ? 0 : offset.back(); }

  // x_ij of pair k of particle i, for positions x (Vec<D>).
  template <class V>
  V displacement(std::span<const V> x, std::size_t i, std::size_t k) const {
    constexpr int n = V::RowsAtCompileTime;
    if (!frozen.empty()) return V(Eigen::Map<const V>(frozen.data() + n * k));
    V d = x[i] - x[j[k]];
    if (!image.empty() && image[k] != kSameImage)
      for (int a = 0; a < static_cast<int>(d.size()); ++a) d[a] += shift[image[k]][a];
    return d;
  }
  template <class V>
  V displacement(std::span<V> x, std::size_t i, std::size_t k) const {
    return displacement(std::span<const V>(x.data(), x.size()), i, k);
  }
};

}  // namespace flumen
