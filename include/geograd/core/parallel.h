#pragma once
// One parallel loop for the whole library: OpenMP with a static schedule (so a
// given thread count always splits work the same way, which determinism needs),
// or a plain loop when OpenMP is off or the range is too small to be worth it.
#include <cstdint>
#include <algorithm>
#include <cstdlib>
#include <exception>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace geograd {

int num_threads();
// Sets the thread count for every later parallel_for and for Eigen's GEMM.
void set_num_threads(int n);
// Reads GEOGRAD_NUM_THREADS if set (called once at start-up by the library).
void init_threads_from_env();

// True inside a parallel_for body (nested loops then run serially).
inline bool omp_in_parallel_region() {
#ifdef _OPENMP
  return omp_in_parallel();
#else
  return false;
#endif
}

// Calls body(begin, end) on disjoint chunks of [0, n). `grain` is the smallest
// chunk that pays for a thread; below 2*grain the loop runs serially.
template <class Body>
void parallel_for(int64_t n, int64_t grain, const Body& body) {
  if (n <= 0) return;
#ifdef _OPENMP
  const int threads = num_threads();
  if (threads > 1 && n >= 2 * grain && !omp_in_parallel()) {
    const int64_t chunks = std::min<int64_t>(threads, n / grain);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int64_t c = 0; c < chunks; ++c) {
      const int64_t begin = n * c / chunks, end = n * (c + 1) / chunks;
      body(begin, end);
    }
    return;
  }
#endif
  body(int64_t{0}, n);
}

// Calls body(i) for every item i in [0, n), one item per task. An exception must
// not escape an OpenMP region (it would end the process), so each item's is
// caught and the one from the lowest index is rethrown after the loop: a bad
// item gives the same error at any thread count.
template <class Body>
void parallel_for_each(int64_t n, const Body& body) {
  std::vector<std::exception_ptr> errors(static_cast<size_t>(std::max<int64_t>(n, 0)));
  parallel_for(n, 1, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      try {
        body(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace geograd
