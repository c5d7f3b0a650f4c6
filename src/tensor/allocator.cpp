#include "geograd/tensor/allocator.h"

#include <cstdlib>
#include <mutex>
#include <new>
#include <unordered_map>
#include <vector>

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
  if (!p) throw std::bad_alloc();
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
