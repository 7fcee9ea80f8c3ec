// Cell-linked-list neighbour search (seed section 3.3, slide 42) in 2D and 3D.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "flumen/neighbour_list.hpp"
#include "flumen/types.hpp"

namespace flumen {

class Kernel;

// Bins particles into cells of side >= the support radius, sorted by cell with a
// counting sort; a query scans the 3^d cells around a particle. Along a periodic axis
// the cells tile the period exactly (at least 3 of them) and the scan wraps around,
// joining a particle to the periodic images of its neighbours. Particles outside the
// box are binned into the nearest edge cell (the run guard reports them); results do
// not depend on the number of threads.
template <int D>
class CellLinkedList {
 public:
  // period[k] > 0 makes axis k periodic with that period (= upper - lower).
  void configure(const Vec<D>& lower, const Vec<D>& upper, double cell_size,
                 const std::array<double, 3>& period = {0, 0, 0});

  // Bins positions; afterwards order() lists particle indices sorted by cell.
  void build(std::span<const Vec<D>> x);
  std::span<const std::uint32_t> order() const { return order_; }

  // Fills all pairs with r <= radius (i != j); evaluates the kernel at smoothing
  // length h for each pair, in batches (one call per block of particles). The kernel
  // reads r from w and overwrites it element by element, so r and w may alias. Given
  // the particle kinds, pairs of two non-fluid particles are left out (no stage uses
  // wall-wall pairs; in 3D they are half the list). With a periodic axis the pairs'
  // images are filled in (NeighbourList::image, shift). A list that holds kept
  // displacements (NeighbourList::frozen non-empty) gets them renewed too.
  void find_neighbours(std::span<const Vec<D>> x, double radius, const Kernel& kernel, double h,
                       NeighbourList& out, std::span<const std::uint8_t> kind = {}) const;

  // Recomputes w and f (and kept displacements, if any) of the existing pairs from
  // current positions (for a list built with a skin: pairs beyond the support get
  // w = f = 0).
  static void refresh_pairs(std::span<const Vec<D>> x, const Kernel& kernel, double h,
                            NeighbourList& list);

  // Calls f(j) for every particle j in the cells around point p (candidates only; in a
  // periodic domain they include images across the period: take the distance with
  // SceneConstants::minimum_image).
  template <class F>
  void for_each_candidate(const Vec<D>& p, F&& f) const {
    for_each_cell_run(p, [&](std::uint32_t first, std::uint32_t last, std::uint8_t) {
      for (std::uint32_t k = first; k < last; ++k) f(order_[k]);
    });
  }

  int cell_coordinate(double x, int axis) const {
    const int c = static_cast<int>((x - lower_[axis]) * inv_cell_[axis]);
    return c < 0 ? 0 : (c >= n_[axis] ? n_[axis] - 1 : c);
  }
  std::size_t cell_count() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }

 private:
  // Calls f(first, last, image) for each run [first, last) of order_ in the 3^d cells
  // around p; image codes the periodic offset (o + 1) . (1, 3, 9) of the cell's copy.
  template <class F>
  void for_each_cell_run(const Vec<D>& p, F&& f) const {
    std::array<int, 3> c{0, 0, 0};
    for (int k = 0; k < D; ++k) c[k] = cell_coordinate(p[k], k);
    const int dz = D == 3 ? 1 : 0;
    for (int oz = -dz; oz <= dz; ++oz) {
      int cz = c[2] + oz, iz = 1;
      if (!wrap(cz, 2, iz)) continue;
      for (int oy = -1; oy <= 1; ++oy) {
        int cy = c[1] + oy, iy = 1;
        if (!wrap(cy, 1, iy)) continue;
        if (!periodic_[0]) {
          // Three cells in a row are contiguous in order_: one run.
          const int x0 = std::max(c[0] - 1, 0), x1 = std::min(c[0] + 1, n_[0] - 1);
          f(cell_start_[linear(x0, cy, cz)], cell_start_[linear(x1, cy, cz) + 1],
            static_cast<std::uint8_t>(1 + 3 * iy + 9 * iz));
          continue;
        }
        for (int ox = -1; ox <= 1; ++ox) {
          int cx = c[0] + ox, ix = 1;
          wrap(cx, 0, ix);
          const std::size_t cell = linear(cx, cy, cz);
          f(cell_start_[cell], cell_start_[cell + 1],
            static_cast<std::uint8_t>(ix + 3 * iy + 9 * iz));
        }
      }
    }
  }
  // Brings cell index c along axis k into range: false if outside a non-periodic axis;
  // along a periodic one wraps it, image = 0 (copy one period below), 1, 2 (above).
  bool wrap(int& c, int k, int& image) const {
    image = 1;
    if (k >= D) return c == 0;
    if (c >= 0 && c < n_[k]) return true;
    if (!periodic_[k]) return false;
    image = c < 0 ? 0 : 2;
    c = c < 0 ? c + n_[k] : c - n_[k];
    return true;
  }
  std::size_t linear(int cx, int cy, int cz) const {
    return static_cast<std::size_t>(cx) +
           static_cast<std::size_t>(n_[0]) * (cy + static_cast<std::size_t>(n_[1]) * cz);
  }
  Vec<D> lower_ = Vec<D>::Zero();
  std::array<double, 3> inv_cell_{1, 1, 1}, period_{0, 0, 0};
  std::array<bool, 3> periodic_{false, false, false};
  std::array<int, 3> n_{1, 1, 1};
  std::vector<std::uint32_t> cell_of_, order_, cell_start_, cursor_;
  // find_neighbours' copies of positions and fluid flags in cell order (scratch).
  mutable std::vector<Vec<D>> sorted_x_;
  mutable std::vector<std::uint8_t> sorted_fluid_;
};

extern template class CellLinkedList<2>;
extern template class CellLinkedList<3>;

}  // namespace flumen
