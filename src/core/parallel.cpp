#include "geograd/core/parallel.h"

#include <Eigen/Core>
#include <algorithm>
#include <string>

#include "geograd/core/error.h"

namespace geograd {
namespace {
int& thread_count() {
  static int n = [] {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
  }();
  return n;
}
}  // namespace

int num_threads() { return thread_count(); }

void set_num_threads(int n) {
  GEOGRAD_CHECK(n >= 1, "thread count must be at least 1, got ", n);
  thread_count() = n;
}

void init_threads_from_env() {
  if (const char* env = std::getenv("GEOGRAD_NUM_THREADS")) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    GEOGRAD_CHECK(end != env && *end == '\0' && n >= 1,
                  "GEOGRAD_NUM_THREADS must be a positive integer, got '", env, "'");
    set_num_threads(static_cast<int>(n));
  }
}

// Honour GEOGRAD_NUM_THREADS in every program that links the library. Eigen
// itself stays single-threaded: kernels::gemm splits products across threads.
static const bool threads_from_env = (Eigen::setNbThreads(1), init_threads_from_env(), true);

}  // namespace geograd
