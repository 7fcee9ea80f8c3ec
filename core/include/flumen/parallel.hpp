// Parallel loops over particles (TBB): stages gather, so results are thread-count independent.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cstddef>

namespace flumen {

inline constexpr std::size_t kParticleGrain = 256;

// f(i) for i in [0, n), in parallel blocks. f must write only particle i's data.
template <class F>
void for_each_particle(std::size_t n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kParticleGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
                    });
}

// f(begin, end) over blocks of [0, n).
template <class F>
void for_each_block(std::size_t n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kParticleGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); });
}

// max over i of f(i) (exact for any thread count); `init` for an empty range.
template <class F>
double reduce_max(std::size_t n, double init, F&& f) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, kParticleGrain), init,
      [&](const tbb::blocked_range<std::size_t>& r, double m) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) m = std::max(m, f(i));
        return m;
      },
      [](double a, double b) { return std::max(a, b); });
}

// sum over i of f(i). The blocks and the order in which their partial sums are added
// depend only on n (tbb::parallel_deterministic_reduce with a simple partitioner), so
// the result is bitwise the same for any thread count.
template <class F>
double reduce_sum(std::size_t n, F&& f) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, n, kParticleGrain), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double s) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) s += f(i);
        return s;
      },
      [](double a, double b) { return a + b; });
}

}  // namespace flumen
