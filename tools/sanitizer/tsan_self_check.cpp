// tools/sanitize.sh thread's check of itself: with TBB left uninstrumented and the
// fork/join annotations of flumen/parallel.hpp, ThreadSanitizer must report a race between
// the blocks of a parallel loop (built with -DRACE) and nothing for a loop that reads what
// the caller wrote before it and writes only its own elements.
#include <cstdio>
#include <vector>

#include "flumen/parallel.hpp"

int main() {
  std::vector<double> v(100000, 1.0);
  v[0] = 2;  // written by the caller before the loops, read inside them
  std::vector<double> out(v.size());
  flumen::for_each_particle(v.size(), [&](std::size_t i) { out[i] = 2 * v[i]; });
  double sum = flumen::reduce_sum(v.size(), [&](std::size_t i) { return out[i]; });
#ifdef RACE
  double shared = 0;  // every block adds to one variable: a data race
  flumen::for_each_block(v.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) shared += v[i];
  });
  sum += shared;
#endif
  std::printf("%g\n", sum);
}
