// The two roofs of this machine for the pair loops (issue 12, point 2; docs/performance.md,
// "Roofline"): the memory bandwidth of the STREAM triad (McCalpin 1995) and the
// double-precision flop rate of independent multiply-add chains, both as this build's
// compiler makes them (no -march: SSE2, two doubles a vector), at 1 and 2 threads.
// Usage: roofline_bench [--mib N] (N MiB per triad array, default 256).
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// a_i = b_i + s c_i over arrays far larger than the caches: 24 bytes moved per element
// (STREAM's count; the write-allocate read of a_i is not counted). Best of `repeats`.
double triad_bytes_per_second(std::size_t n, int repeats) {
  std::vector<double> a(n), b(n), c(n);
  // First touch in parallel, so that the pages are spread as the triad will use them.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) a[i] = 0, b[i] = 1, c[i] = 2;
  });
  double best = 1e30;
  for (int k = 0; k < repeats; ++k) {
    const double s = 1.0 + 1e-3 * k;
    const auto t0 = Clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) a[i] = b[i] + s * c[i];
    });
    best = std::min(best, seconds_since(t0));
  }
  if (a[n / 2] != 1.0 + 2.0 * (1.0 + 1e-3 * (repeats - 1))) std::fprintf(stderr, "triad check\n");
  return 24.0 * static_cast<double>(n) / best;
}

// Independent chains x <- x a + b (a multiply and an add, 2 flops per lane), 12 vectors of
// two doubles (SSE2, which this build targets), enough to hide the latency of the adder
// and the multiplier; kept in registers. Best of `repeats` over all threads, each doing
// `iterations`. (GCC's vector extension: an array of doubles was kept on the stack.)
// The same with scalar doubles gives the roof of loops the compiler does not vectorise
// (the pair loops, whose neighbours are gathered one by one).
using Double2 = double __attribute__((vector_size(16)));

inline double lane(double x, int) {
  return x;
}
inline double lane(Double2 x, int l) {
  return x[l];
}

template <class T>
double flops_per_second(long iterations, int threads, int repeats) {
  constexpr int kChains = 12, kLanes = sizeof(T) / sizeof(double);
  double best = 1e30, sink = 0;
  for (int k = 0; k < repeats; ++k) {
    std::vector<double> out(threads);
    const auto t0 = Clock::now();
    tbb::parallel_for(0, threads, [&](int t) {
      T x[kChains];
      for (int c = 0; c < kChains; ++c) x[c] = T{} + (1.0 + 1e-3 * c + t);
      const T a = T{} + 0.999999, b = T{} + 1e-6;
      for (long it = 0; it < iterations; ++it) {
#pragma GCC unroll 12
        for (int c = 0; c < kChains; ++c) x[c] = x[c] * a + b;
      }
      double s = 0;
      for (int c = 0; c < kChains; ++c)
        for (int l = 0; l < kLanes; ++l) s += lane(x[c], l);
      out[t] = s;
    });
    best = std::min(best, seconds_since(t0));
    for (double v : out) sink += v;
  }
  if (sink == 0) std::fprintf(stderr, "flop check\n");
  return 2.0 * kLanes * kChains * static_cast<double>(iterations) * threads / best;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t mib = 256;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--mib") == 0 && k + 1 < argc) {
      mib = std::strtoul(argv[++k], nullptr, 10);
    } else {
      std::fprintf(stderr, "usage: roofline_bench [--mib N]\n");
      return 2;
    }
  }
  if (mib < 16) {
    std::fprintf(stderr, "roofline_bench: --mib must be at least 16 (arrays beyond the caches)\n");
    return 2;
  }
  const std::size_t n = mib * (1u << 20) / sizeof(double);
  std::printf("threads  triad GB/s  GFLOP/s SSE2  GFLOP/s scalar  ridge flop/byte (scalar)\n");
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const double bw = triad_bytes_per_second(n, 10);
    const double vector = flops_per_second<Double2>(20'000'000, threads, 5);
    const double scalar = flops_per_second<double>(20'000'000, threads, 5);
    std::printf("%7d  %10.2f  %12.2f  %14.2f  %24.2f\n", threads, bw * 1e-9, vector * 1e-9,
                scalar * 1e-9, scalar / bw);
  }
  return 0;
}
