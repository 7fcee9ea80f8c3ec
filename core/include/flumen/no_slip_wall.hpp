// The no-slip velocity of wall particles for viscous terms, shared by the viscous stages.
#pragma once

#include <span>

#include "flumen/kernel_row.hpp"
#include "flumen/neighbour_list.hpp"
#include "flumen/parallel.hpp"
#include "flumen/types.hpp"

namespace flumen {

// Each wall particle's velocity mirrored through the wall, u_w' = 2 u_w - (Shepard mean of
// its fluid neighbours' velocities), so that a viscous pair term with it sees no slip at
// the wall (Adami, Hu & Adams 2012, eqs. 22-23); u_w where it has no fluid neighbour.
// Writes out[w] for wall particles only.
template <int D>
void no_slip_wall_velocity(const NeighbourList& nl, std::span<const std::uint8_t> kind,
                           std::span<const Vec<D>> u, std::span<Vec<D>> out) {
  for_each_particle(kind.size(), [&](std::size_t w) {
    if (kind[w] != kWall) return;
    double sum_w = 0;
    Vec<D> sum_u = Vec<D>::Zero();
    const KernelRow kv(nl, w);
    for (std::size_t k = nl.begin(w); k < nl.end(w); ++k) {
      const std::uint32_t f = nl.j[k];
      if (kind[f] != kFluid) continue;
      sum_w += kv.w(k);
      sum_u += kv.w(k) * u[f];
    }
    out[w] = sum_w > 0 ? Vec<D>(2 * u[w] - sum_u / sum_w) : Vec<D>(u[w]);
  });
}

}  // namespace flumen
