#include "geograd/core/parallel.h"

#include <atomic>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace geograd {
namespace {

TEST(ParallelForEach, CallsTheBodyOncePerItem) {
  std::vector<std::atomic<int>> calls(37);
  parallel_for_each(37, [&](int64_t i) { ++calls[i]; });
  for (const auto& c : calls) EXPECT_EQ(c.load(), 1);
  parallel_for_each(0, [&](int64_t) { FAIL() << "no items, no calls"; });
}

TEST(ParallelForEach, RethrowsTheLowestItemsErrorAtAnyThreadCount) {
  const int saved = num_threads();
  for (int threads : {1, 2, 4}) {
    set_num_threads(threads);
    std::atomic<int> done{0};
    try {
      parallel_for_each(40, [&](int64_t i) {
        if (i == 7 || i == 13 || i == 39) throw std::out_of_range("item " + std::to_string(i));
        ++done;
      });
      ADD_FAILURE() << "no exception at " << threads << " threads";
    } catch (const std::out_of_range& e) {  // the original type, not a copy as another type
      EXPECT_EQ(std::string(e.what()), "item 7") << threads << " threads";
    }
    EXPECT_EQ(done.load(), 37) << "the other items still run";
  }
  set_num_threads(saved);
}

}  // namespace
}  // namespace geograd
