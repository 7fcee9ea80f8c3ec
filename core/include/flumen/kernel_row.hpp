// The kernel values of one particle's neighbour pairs, as a pair stage reads them.
#pragma once

#include <cstddef>

#include "flumen/neighbour_list.hpp"

namespace flumen {

// W_ij and F_ij of the pairs of particle i, indexed by the pair k of the list
// (nl.begin(i) <= k < nl.end(i)). Where the list stores kernel values (the default) they
// are read from it; where it keeps only its pairs (discretisation.kernel_values
// "computed") they are computed here for the whole row, from r_ij at the positions of
// the list's last renewal (NeighbourList::positions, or the kept x_ij under dual time
// stepping), the values the list would have stored. One batched kernel call per
// particle, never one per pair, into buffers of the calling thread. Rows may nest (the
// row of j inside the row of i); a row is valid until it goes out of scope.
//
//   const KernelRow kv(c.neighbours, i);
//   for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) sum += m[nl.j[k]] * kv.w(k);
class KernelRow {
 public:
  KernelRow(const NeighbourList& nl, std::size_t i) {
    if (!nl.computed_kernel_values) {
      w_ = nl.w.data();
      f_ = nl.f.data();
      return;
    }
    compute(nl, i);
  }
  ~KernelRow() {
    if (scratch_) release();
  }
  KernelRow(const KernelRow&) = delete;
  KernelRow& operator=(const KernelRow&) = delete;

  double w(std::size_t k) const { return w_[k - first_]; }  // W(r_ij, h)
  double f(std::size_t k) const { return f_[k - first_]; }  // F_ij = (1/r) dW/dr

 private:
  void compute(const NeighbourList& nl, std::size_t i);
  void release();

  const double* w_ = nullptr;
  const double* f_ = nullptr;
  std::size_t first_ = 0;
  bool scratch_ = false;  // holds a level of the thread's buffers
};

}  // namespace flumen
