#pragma once
// Runs body(i) for i in [0, n) over geograd::parallel_for, one mesh per call.
// An exception must not escape an OpenMP region (it would terminate the
// process), so each one is caught and the one from the lowest index is
// rethrown after the loop: a bad file gives the same error at any thread count.
#include <exception>
#include <vector>

#include "geograd/core/parallel.h"

namespace geograd::mesh::detail {

template <class Body>
void for_each_mesh(int64_t n, const Body& body) {
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n > 0 ? n : 0));
  parallel_for(n, 1, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      try {
        body(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  });
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace geograd::mesh::detail
