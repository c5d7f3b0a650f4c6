#pragma once
// Caching allocator for tensor buffers. Blocks are 64-byte aligned and rounded up
// to size classes (four per power of two); a freed block goes back on its class's
// free list and the next request of that class reuses it, so a training loop in
// steady state asks the kernel for no fresh pages. Memory is returned only by
// release_cached().
#include <cstddef>
#include <cstdint>

#include "geograd/core/error.h"

namespace geograd {

void* cached_alloc(size_t bytes);
void cached_free(void* p, size_t bytes);

struct AllocatorStats {
  int64_t live_bytes = 0;     // held by tensors now
  int64_t cached_bytes = 0;   // parked on free lists
  int64_t system_allocs = 0;  // blocks ever obtained from the system
  int64_t cache_hits = 0;
};
AllocatorStats allocator_stats();
void release_cached();  // hand every parked block back to the system

// While one exists, tensor memory may grow by at most `bytes` over what is live
// when it is made; an allocation past that throws AllocationLimitExceeded (one
// the system refuses, a geograd::Error). A loader building a network from an untrusted file's
// configuration bounds it by the weights the file holds, so no file can make it
// allocate more than its own size.
class AllocationLimitExceeded : public Error {
 public:
  using Error::Error;
};

class AllocationLimit {
 public:
  explicit AllocationLimit(int64_t bytes);
  ~AllocationLimit();
  AllocationLimit(const AllocationLimit&) = delete;
  AllocationLimit& operator=(const AllocationLimit&) = delete;

 private:
  int64_t previous_;
};

}  // namespace geograd
