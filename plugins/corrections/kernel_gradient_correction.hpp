// First-order kernel-gradient correction (Randles & Libersky 1996; Bonet & Lok 1999).
#pragma once

#include <cstdint>
#include <span>

#include "flumen/kernel_row.hpp"
#include "flumen/neighbour_list.hpp"
#include "flumen/types.hpp"

namespace flumen::corrections {

// A_i = sum_j V_j grad_i W_ij (x) (x_j - x_i) = -sum_j V_j F_ij x_ij x_ij^T
// (seed slides 40-41; docs/physics/fluid.md 2.10), so that A_i^{-1} sum_j (f_j - f_i) grad_i W_ij
// V_j is exact for every linear f. Writes L_i = A_i^{-1}, or the identity (the uncorrected
// gradient) where |det A_i| < min_determinant (an isolated particle, a thin splash: A is 1 in the
// bulk, about 1/4 at a free edge and 1/20 at a free corner, so 1e-3 separates a near-singular A
// from a corner); returns how many particles fell back. `include[j]` says which neighbours take
// part (e.g. fluid only).
template <int D>
std::size_t kernel_gradient_correction(std::span<const Vec<D>> x, std::span<const double> volume,
                                       const NeighbourList& nl,
                                       std::span<const std::uint8_t> include,
                                       double min_determinant,
                                       std::span<Eigen::Matrix<double, D, D>> L);

// The same for one particle: writes A_i^{-1} into L and returns true, or returns false
// (L untouched) where |det A_i| < min_determinant or fewer than min_neighbours included
// neighbours lie within the kernel support (W > 0).
template <int D>
bool renormalisation_matrix(std::size_t i, std::span<const Vec<D>> x,
                            std::span<const double> volume, const NeighbourList& nl,
                            std::span<const std::uint8_t> include, double min_determinant,
                            std::size_t min_neighbours, Eigen::Matrix<double, D, D>& L);

// The corrected gradient of f at particle i: L_i sum_j (f_j - f_i) grad_i W_ij V_j.
template <int D>
Vec<D> corrected_gradient(std::size_t i, std::span<const Vec<D>> x, std::span<const double> volume,
                          std::span<const double> f, const NeighbourList& nl,
                          std::span<const std::uint8_t> include,
                          const Eigen::Matrix<double, D, D>& L) {
  Vec<D> g = Vec<D>::Zero();
  const KernelRow kv(nl, i);
  for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
    const std::uint32_t j = nl.j[k];
    if (!include.empty() && !include[j]) continue;
    g += ((f[j] - f[i]) * volume[j] * kv.f(k)) * nl.displacement(x, i, k);
  }
  return L * g;
}

}  // namespace flumen::corrections
