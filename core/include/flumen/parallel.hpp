// Parallel loops over particles (TBB): stages gather, so results are thread-count independent.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cstddef>

// ThreadSanitizer build (tools/sanitize.sh thread): GCC defines __SANITIZE_THREAD__,
// clang answers __has_feature(thread_sanitizer).
#if defined(__SANITIZE_THREAD__)
#define FLUMEN_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define FLUMEN_TSAN 1
#endif
#endif
#ifdef FLUMEN_TSAN
#include <sanitizer/tsan_interface.h>
#endif

namespace flumen {

inline constexpr std::size_t kParticleGrain = 256;

namespace detail {
// Debian's libtbb is not instrumented, so ThreadSanitizer cannot see that a parallel
// loop's tasks start after the caller's writes and end before its next reads: each
// wrapper below says so by hand (fork: release before the loop, acquire at the start
// of each block; join: release at the end of each block, acquire after the loop). The
// blocks of one loop stay unordered among themselves, so a race between them is still
// reported. Without ThreadSanitizer these are empty and vanish.
#ifdef FLUMEN_TSAN
inline char tsan_fork_token, tsan_join_token;
inline void tsan_fork() {
  __tsan_release(&tsan_fork_token);
}
inline void tsan_block_begin() {
  __tsan_acquire(&tsan_fork_token);
}
inline void tsan_block_end() {
  __tsan_release(&tsan_join_token);
}
inline void tsan_join() {
  __tsan_acquire(&tsan_join_token);
}
#else
inline void tsan_fork() {}
inline void tsan_block_begin() {}
inline void tsan_block_end() {}
inline void tsan_join() {}
#endif
}  // namespace detail

// f(begin, end) over blocks of [0, n) of about `grain` indices each.
template <class F>
void for_each_block(std::size_t n, std::size_t grain, F&& f) {
  detail::tsan_fork();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      detail::tsan_block_begin();
                      f(r.begin(), r.end());
                      detail::tsan_block_end();
                    });
  detail::tsan_join();
}

// f(begin, end) over blocks of [0, n).
template <class F>
void for_each_block(std::size_t n, F&& f) {
  for_each_block(n, kParticleGrain, f);
}

// f(i) for i in [0, n), in parallel blocks. f must write only particle i's data.
template <class F>
void for_each_particle(std::size_t n, F&& f) {
  for_each_block(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) f(i);
  });
}

// f(b) for each b in [0, n) as its own task (n coarse blocks of work).
template <class F>
void for_each_task(std::size_t n, F&& f) {
  for_each_block(n, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b != end; ++b) f(b);
  });
}

// max over i of f(i) (exact for any thread count); `init` for an empty range.
template <class F>
double reduce_max(std::size_t n, double init, F&& f) {
  detail::tsan_fork();
  const double m = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, kParticleGrain), init,
      [&](const tbb::blocked_range<std::size_t>& r, double m) {
        detail::tsan_block_begin();
        for (std::size_t i = r.begin(); i != r.end(); ++i) m = std::max(m, f(i));
        detail::tsan_block_end();
        return m;
      },
      [](double a, double b) { return std::max(a, b); });
  detail::tsan_join();
  return m;
}

// The smallest i in [0, n) with bad(i), or n if there is none (exact for any thread
// count: a block stops at its first hit, and blocks after a known hit are skipped).
template <class F>
std::size_t reduce_first(std::size_t n, F&& bad) {
  detail::tsan_fork();
  const std::size_t first = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, kParticleGrain), n,
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t m) {
        detail::tsan_block_begin();
        for (std::size_t i = r.begin(); i != r.end() && i < m; ++i)
          if (bad(i)) {
            m = i;
            break;
          }
        detail::tsan_block_end();
        return m;
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); });
  detail::tsan_join();
  return first;
}

// sum over i of f(i). The blocks and the order in which their partial sums are added
// depend only on n (tbb::parallel_deterministic_reduce with a simple partitioner), so
// the result is bitwise the same for any thread count.
template <class F>
double reduce_sum(std::size_t n, F&& f) {
  detail::tsan_fork();
  const double s = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, n, kParticleGrain), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double s) {
        detail::tsan_block_begin();
        for (std::size_t i = r.begin(); i != r.end(); ++i) s += f(i);
        detail::tsan_block_end();
        return s;
      },
      [](double a, double b) { return a + b; });
  detail::tsan_join();
  return s;
}

}  // namespace flumen
