// Cell-linked-list binning (counting sort) and neighbour-pair construction.
#include "flumen/cell_linked_list.hpp"

#include <cmath>

#include "flumen/error.hpp"
#include "flumen/kernel.hpp"
#include "flumen/parallel.hpp"

namespace flumen {

template <int D>
void CellLinkedList<D>::configure(const Vec<D>& lower, const Vec<D>& upper, double cell_size,
                                  const std::array<double, 3>& period) {
  if (!(cell_size > 0)) throw InputError("cell size must be positive");
  lower_ = lower;
  n_ = {1, 1, 1};
  inv_cell_ = {1, 1, 1};
  double cells = 1;
  for (int k = 0; k < D; ++k) {
    periodic_[k] = period[k] > 0;
    period_[k] = period[k];
    if (periodic_[k]) {
      // Cells tile the period exactly; the 3-cell stencil needs three distinct cells.
      const double n = std::floor(period[k] / cell_size * (1 + 1e-12));
      if (!(n < 4e8)) throw InputError("periodic axis: more than 4e8 cells along it");
      n_[k] = static_cast<int>(n);
      if (n_[k] < 3)
        throw InputError("periodic axis " + std::string(1, "xyz"[k]) + ": the period " +
                         std::to_string(period[k]) + " m must be at least 3 kernel supports (" +
                         std::to_string(3 * cell_size) + " m)");
      inv_cell_[k] = n_[k] / period[k];
    } else {
      inv_cell_[k] = 1.0 / cell_size;
      const double n = std::ceil((upper[k] - lower[k]) * inv_cell_[k]);
      if (!(n < 4e8))  // also a NaN; the cast below would be undefined
        throw InputError(
            "domain of more than 4e8 cells along an axis is too large for the cell "
            "list: shrink the domain box");
      n_[k] = std::max(1, static_cast<int>(n));
    }
    cells *= n_[k];
  }
  if (cells > 4e8)
    throw InputError("domain of " + std::to_string(cells) +
                     " cells is too large for the cell list: shrink the domain box");
  cell_start_.assign(static_cast<std::size_t>(cells) + 1, 0);
}

template <int D>
void CellLinkedList<D>::build(std::span<const Vec<D>> x) {
  const std::size_t n = x.size();
  cell_of_.resize(n);
  order_.resize(n);
  for_each_particle(n, [&](std::size_t i) {
    std::array<int, 3> c{0, 0, 0};
    for (int k = 0; k < D; ++k) c[k] = cell_coordinate(x[i][k], k);
    cell_of_[i] = static_cast<std::uint32_t>(linear(c[0], c[1], c[2]));
  });
  // Counting sort by cell; stable, so equal cells keep index order (deterministic).
  std::fill(cell_start_.begin(), cell_start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  // Reuse order_ as the fill cursor via a second pass over a copy of the starts.
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    order_[cursor_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

namespace {
// Fixed blocks (independent of the thread count), so results are deterministic.
constexpr std::size_t kBlock = 512;

// The list's renewal: the positions its values are computed from, and what computes them.
template <int D>
void renew(std::span<const Vec<D>> x, const Kernel& kernel, double h, NeighbourList& nl) {
  nl.positions.resize(x.size() * D);
  for_each_particle(x.size(), [&](std::size_t i) {
    for (int a = 0; a < D; ++a) nl.positions[D * i + a] = x[i][a];
  });
  nl.dimension = D;
  nl.kernel = &kernel;
  nl.h = h;
}
}  // namespace

template <int D>
void CellLinkedList<D>::find_neighbours(std::span<const Vec<D>> x, double radius,
                                        const Kernel& kernel, double h, NeighbourList& out,
                                        std::span<const std::uint8_t> kind) const {
  // Two scans of the candidates (count, then fill) keep memory at the pairs
  // themselves; with a Verlet skin the list is rebuilt only every few steps. The scans
  // read a copy of the positions in cell order, so that each run of candidates is
  // contiguous in memory.
  const std::size_t n = x.size();
  const std::size_t n_blocks = (n + kBlock - 1) / kBlock;
  const double r2max = radius * radius;
  const bool periodic = periodic_[0] || periodic_[1] || periodic_[2];
  const bool keep_displacements = !out.frozen.empty();
  // shift[code] = -o . period for the image offsets o in {-1, 0, 1}^3.
  for (int code = 0; code < 27; ++code) {
    const int o[3] = {code % 3 - 1, (code / 3) % 3 - 1, code / 9 - 1};
    for (int k = 0; k < 3; ++k) out.shift[code][k] = -o[k] * period_[k];
  }
  Vec<D> shift[27];
  for (int code = 0; code < 27; ++code)
    for (int k = 0; k < D; ++k) shift[code][k] = out.shift[code][k];
  sorted_x_.resize(n);
  sorted_fluid_.resize(n);
  for_each_particle(n, [&](std::size_t q) {
    sorted_x_[q] = x[order_[q]];
    sorted_fluid_[q] = kind.empty() || kind[order_[q]] == kFluid;
  });
  const Vec<D>* const sx = sorted_x_.data();
  const std::uint8_t* const sfluid = sorted_fluid_.data();
  const std::uint32_t* const order = order_.data();
  out.offset.resize(n + 1);
  out.offset[0] = 0;
  for_each_task(n_blocks, [&](std::size_t b) {
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) {
      std::uint32_t count = 0;
      const Vec<D> xi = x[i];
      const bool any = kind.empty() || kind[i] == kFluid;  // i pairs with every kind
      for_each_cell_run(xi, [&](std::uint32_t first, std::uint32_t last, std::uint8_t image) {
        const Vec<D> xs = xi + shift[image];
        // Branch-free (& not &&): a third of the candidates are accepted, unpredictably.
        const bool same_image = image == NeighbourList::kSameImage;
        for (std::uint32_t q = first; q < last; ++q)
          count += ((xs - sx[q]).squaredNorm() <= r2max) & (any | sfluid[q]) &
                   ((order[q] != i) | !same_image);
      });
      out.offset[i + 1] = count;
    }
  });
  for (std::size_t i = 0; i < n; ++i) out.offset[i + 1] += out.offset[i];
  const std::size_t pairs = out.offset[n];
  // A list that keeps only its pairs holds no kernel values (KernelRow computes them).
  const bool store_kernel = !out.computed_kernel_values;
  renew<D>(x, kernel, h, out);
  if (!store_kernel && !out.w.empty()) {
    std::vector<double>().swap(out.w);
    std::vector<double>().swap(out.f);
  }
  if (out.j.size() < pairs) {
    // Grow by 1/8 beyond the need, so that a run settles to no allocation per step. The
    // old arrays are freed first (their contents are rewritten below): growing in place
    // would hold old and new at once, the run's peak memory.
    const std::size_t cap = pairs + pairs / 8;
    if (store_kernel)
      for (auto* v : {&out.w, &out.f}) {
        std::vector<double>().swap(*v);
        v->resize(cap);
      }
    std::vector<std::uint32_t>().swap(out.j);
    out.j.resize(cap);
    if (periodic) std::vector<std::uint8_t>().swap(out.image);
  }
  if (periodic && out.image.size() < out.j.size()) out.image.resize(out.j.size());
  if (!periodic) out.image.clear();
  // Dual time stepping keeps x_ij with the list (NeighbourList::frozen): renewed here.
  if (keep_displacements && out.frozen.size() < pairs * D) {
    std::vector<double>().swap(out.frozen);
    out.frozen.resize((pairs + pairs / 8) * D);
  }
  for_each_task(n_blocks, [&](std::size_t b) {
    // Every candidate is written to a local buffer and kept by advancing the cursor by
    // the test's outcome (no branch); full buffers and each particle's end flush it.
    constexpr std::uint32_t kBuffer = 256;
    std::uint32_t cand_q[kBuffer];
    double cand_r2[kBuffer];
    std::uint8_t cand_image[kBuffer];
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) {
      std::size_t k = out.offset[i];
      const Vec<D> xi = x[i];
      const bool any = kind.empty() || kind[i] == kFluid;
      std::uint32_t c = 0;
      const auto flush = [&] {
        for (std::uint32_t t = 0; t < c; ++t, ++k) {
          const std::uint32_t q = cand_q[t];
          out.j[k] = order[q];
          if (store_kernel) out.w[k] = std::sqrt(cand_r2[t]);
          if (periodic) out.image[k] = cand_image[t];
          if (keep_displacements) {
            // As NeighbourList::displacement: x_i - x_j, then the image's shift.
            Vec<D> d = xi - sx[q];
            if (cand_image[t] != NeighbourList::kSameImage) d += shift[cand_image[t]];
            for (int a = 0; a < D; ++a) out.frozen[D * k + a] = d[a];
          }
        }
        c = 0;
      };
      for_each_cell_run(xi, [&](std::uint32_t first, std::uint32_t last, std::uint8_t image) {
        const Vec<D> xs = xi + shift[image];
        const bool same_image = image == NeighbourList::kSameImage;
        for (std::uint32_t q = first; q < last; ++q) {
          const double r2 = (xs - sx[q]).squaredNorm();
          cand_q[c] = q;
          cand_r2[c] = r2;
          cand_image[c] = image;
          c += (r2 <= r2max) & (any | sfluid[q]) & ((order[q] != i) | !same_image);
          if (c == kBuffer) flush();
        }
      });
      flush();
    }
    if (!store_kernel) return;
    const std::size_t p0 = out.offset[b * kBlock], p1 = out.offset[end];
    // r is read from w and overwritten element by element (allowed by Kernel::evaluate).
    kernel.evaluate(std::span<const double>(out.w.data() + p0, p1 - p0), h,
                    std::span<double>(out.w.data() + p0, p1 - p0),
                    std::span<double>(out.f.data() + p0, p1 - p0));
  });
}

template <int D>
void CellLinkedList<D>::refresh_pairs(std::span<const Vec<D>> x, const Kernel& kernel, double h,
                                      NeighbourList& nl) {
  const std::size_t n = x.size();
  const std::size_t n_blocks = (n + kBlock - 1) / kBlock;
  const bool keep_displacements = !nl.frozen.empty();
  renew<D>(x, kernel, h, nl);
  // Kernel values computed by the stages: only kept displacements need renewing.
  if (nl.computed_kernel_values && !keep_displacements) return;
  for_each_task(n_blocks, [&](std::size_t b) {
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i)
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        // x_ij from the current positions (displacement() would return the kept one).
        Vec<D> d = x[i] - x[nl.j[k]];
        if (!nl.image.empty() && nl.image[k] != NeighbourList::kSameImage)
          for (int a = 0; a < D; ++a) d[a] += nl.shift[nl.image[k]][a];
        if (keep_displacements)
          for (int a = 0; a < D; ++a) nl.frozen[D * k + a] = d[a];
        if (!nl.computed_kernel_values) nl.w[k] = d.norm();
      }
    if (nl.computed_kernel_values) return;
    const std::size_t p0 = nl.offset[b * kBlock], p1 = nl.offset[end];
    // r is read from w and overwritten element by element (allowed by Kernel::evaluate).
    kernel.evaluate(std::span<const double>(nl.w.data() + p0, p1 - p0), h,
                    std::span<double>(nl.w.data() + p0, p1 - p0),
                    std::span<double>(nl.f.data() + p0, p1 - p0));
  });
}

template class CellLinkedList<2>;
template class CellLinkedList<3>;

}  // namespace flumen
