// Renormalisation matrices of the first-order kernel-gradient correction.
#include "kernel_gradient_correction.hpp"

#include <Eigen/LU>
#include <atomic>

#include "flumen/kernel_row.hpp"
#include "flumen/parallel.hpp"

namespace flumen::corrections {

template <int D>
bool renormalisation_matrix(std::size_t i, std::span<const Vec<D>> x,
                            std::span<const double> volume, const NeighbourList& nl,
                            std::span<const std::uint8_t> include, double min_determinant,
                            std::size_t min_neighbours, Eigen::Matrix<double, D, D>& L) {
  using Matrix = Eigen::Matrix<double, D, D>;
  Matrix A = Matrix::Zero();
  std::size_t count = 0;
  const KernelRow kv(nl, i);
  for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
    const std::uint32_t j = nl.j[k];
    if (!include.empty() && !include[j]) continue;
    const Vec<D> xij = nl.displacement(x, i, k);
    A -= (volume[j] * kv.f(k)) * xij * xij.transpose();
    count += kv.w(k) > 0;
  }
  if (count < min_neighbours || !(std::abs(A.determinant()) >= min_determinant)) return false;
  L = A.inverse();
  return true;
}

template <int D>
std::size_t kernel_gradient_correction(std::span<const Vec<D>> x, std::span<const double> volume,
                                       const NeighbourList& nl,
                                       std::span<const std::uint8_t> include,
                                       double min_determinant,
                                       std::span<Eigen::Matrix<double, D, D>> L) {
  std::atomic<std::size_t> fallbacks{0};
  for_each_particle(x.size(), [&](std::size_t i) {
    if (renormalisation_matrix<D>(i, x, volume, nl, include, min_determinant, 0, L[i])) return;
    L[i] = Eigen::Matrix<double, D, D>::Identity();
    ++fallbacks;
  });
  return fallbacks.load();
}

template std::size_t kernel_gradient_correction<2>(std::span<const Vec<2>>, std::span<const double>,
                                                   const NeighbourList&,
                                                   std::span<const std::uint8_t>, double,
                                                   std::span<Eigen::Matrix<double, 2, 2>>);
template std::size_t kernel_gradient_correction<3>(std::span<const Vec<3>>, std::span<const double>,
                                                   const NeighbourList&,
                                                   std::span<const std::uint8_t>, double,
                                                   std::span<Eigen::Matrix<double, 3, 3>>);

template bool renormalisation_matrix<2>(std::size_t, std::span<const Vec<2>>,
                                        std::span<const double>, const NeighbourList&,
                                        std::span<const std::uint8_t>, double, std::size_t,
                                        Eigen::Matrix<double, 2, 2>&);
template bool renormalisation_matrix<3>(std::size_t, std::span<const Vec<3>>,
                                        std::span<const double>, const NeighbourList&,
                                        std::span<const std::uint8_t>, double, std::size_t,
                                        Eigen::Matrix<double, 3, 3>&);

}  // namespace flumen::corrections
