// Kernel values computed per particle for a neighbour list that keeps only its pairs.
#include "flumen/kernel_row.hpp"

#include <cmath>
#include <vector>

#include "flumen/kernel.hpp"
#include "flumen/types.hpp"

namespace flumen {

namespace {
// Each thread's buffers, one level per nested row. They grow to the longest row and
// stay, so a run allocates only in its first steps.
struct RowBuffers {
  std::vector<std::vector<double>> level;
  std::size_t depth = 0;
};
thread_local RowBuffers row_buffers;

// r of each pair of i as CellLinkedList::find_neighbours computes it, |(x_i + shift) -
// x_j| at the renewal's positions, or |x_ij| of the kept displacement: the list that
// computes its kernel values gives the same W and F as the one that stores them.
template <int D>
void pair_distances(const NeighbourList& nl, std::size_t i, double* r) {
  const std::size_t first = nl.begin(i), last = nl.end(i);
  if (!nl.frozen.empty()) {
    for (std::size_t k = first; k < last; ++k)
      r[k - first] = std::sqrt(Eigen::Map<const Vec<D>>(nl.frozen.data() + D * k).squaredNorm());
    return;
  }
  const double* const x = nl.positions.data();
  const Vec<D> xi = Eigen::Map<const Vec<D>>(x + D * i);
  for (std::size_t k = first; k < last; ++k) {
    Vec<D> xs = xi;
    if (!nl.image.empty())
      for (int a = 0; a < D; ++a) xs[a] = xi[a] + nl.shift[nl.image[k]][a];
    r[k - first] = std::sqrt((xs - Eigen::Map<const Vec<D>>(x + D * nl.j[k])).squaredNorm());
  }
}
}  // namespace

void KernelRow::compute(const NeighbourList& nl, std::size_t i) {
  RowBuffers& b = row_buffers;
  if (b.level.size() <= b.depth) b.level.resize(b.depth + 1);
  std::vector<double>& buffer = b.level[b.depth++];
  scratch_ = true;
  first_ = nl.begin(i);
  const std::size_t n = nl.end(i) - first_;
  if (buffer.size() < 2 * n) buffer.resize(2 * n);
  double* const w = buffer.data();
  double* const f = w + n;
  if (nl.dimension == 2)
    pair_distances<2>(nl, i, w);
  else
    pair_distances<3>(nl, i, w);
  // r is read from w and overwritten element by element (allowed by Kernel::evaluate).
  nl.kernel->evaluate(std::span<const double>(w, n), nl.h, std::span<double>(w, n),
                      std::span<double>(f, n));
  w_ = w;
  f_ = f;
}

void KernelRow::release() {
  --row_buffers.depth;
}

}  // namespace flumen
