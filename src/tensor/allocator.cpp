#include "geograd/tensor/allocator.h"

#include <cstdlib>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "geograd/core/error.h"

namespace geograd {
namespace {

constexpr size_t kAlign = 64;

// Size class: 64-byte granules below 1 KiB, else four classes per power of two.
size_t size_class(size_t bytes) {
  if (bytes <= 1024) return (bytes + kAlign - 1) / kAlign * kAlign;
  size_t pow2 = 1024;
  while (pow2 * 2 < bytes) pow2 *= 2;
  const size_t step = pow2 / 4;
  return (bytes + step - 1) / step * step;
}

struct Cache {
  std::mutex mutex;
  std::unordered_map<size_t, std::vector<void*>> free_lists;
  AllocatorStats stats;
  int64_t live_limit = -1;  // AllocationLimit's ceiling on live_bytes; -1: none
};
Cache& cache() {
  static Cache* c = new Cache;  // never destroyed: tensors may outlive static teardown
  return *c;
}

}  // namespace

void* cached_alloc(size_t bytes) {
  if (bytes == 0) bytes = 1;
  const size_t cls = size_class(bytes);
  Cache& c = cache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    GEOGRAD_CHECK_AS(AllocationLimitExceeded,
                     c.live_limit < 0 || c.stats.live_bytes + static_cast<int64_t>(cls) <= c.live_limit,
                     "a tensor of ", bytes, " bytes would pass the allocation limit of ",
                     c.live_limit - c.stats.live_bytes, " more bytes");
    c.stats.live_bytes += static_cast<int64_t>(cls);
    auto it = c.free_lists.find(cls);
    if (it != c.free_lists.end() && !it->second.empty()) {
      void* p = it->second.back();
      it->second.pop_back();
      c.stats.cached_bytes -= static_cast<int64_t>(cls);
      ++c.stats.cache_hits;
      return p;
    }
    ++c.stats.system_allocs;
  }
  void* p = std::aligned_alloc(kAlign, cls);
  if (!p) {
    std::lock_guard<std::mutex> lock(c.mutex);
    c.stats.live_bytes -= static_cast<int64_t>(cls);
    throw Error("out of memory: the system refused " + std::to_string(bytes) + " bytes for a tensor");
  }
  return p;
}

void cached_free(void* p, size_t bytes) {
  if (!p) return;
  if (bytes == 0) bytes = 1;
  const size_t cls = size_class(bytes);
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  c.stats.live_bytes -= static_cast<int64_t>(cls);
  c.stats.cached_bytes += static_cast<int64_t>(cls);
  c.free_lists[cls].push_back(p);
}

AllocatorStats allocator_stats() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.stats;
}

AllocationLimit::AllocationLimit(int64_t bytes) {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  previous_ = c.live_limit;
  c.live_limit = c.stats.live_bytes + bytes;
}

AllocationLimit::~AllocationLimit() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  c.live_limit = previous_;
}

void release_cached() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  for (auto& [cls, list] : c.free_lists) {
    for (void* p : list) std::free(p);
    c.stats.cached_bytes -= static_cast<int64_t>(cls * list.size());
    list.clear();
  }
}

}  // namespace geograd
