// Neighbour pairs of every particle with cached kernel values and gradient factors.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace flumen {

// Compressed rows: the neighbours j of particle i are j[offset[i] .. offset[i+1]),
// excluding i itself, with w = W(r_ij) and f = F_ij = (1/r) dW/dr (grad_i W_ij = f x_ij).
struct NeighbourList {
  std::vector<std::uint32_t> offset;  // size n + 1
  std::vector<std::uint32_t> j;
  std::vector<double> w;
  std::vector<double> f;

  std::size_t begin(std::size_t i) const { return offset[i]; }
  std::size_t end(std::size_t i) const { return offset[i + 1]; }
  std::size_t pair_count() const { return offset.empty() ? 0 : offset.back(); }
};

}  // namespace flumen
