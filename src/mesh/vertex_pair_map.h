#pragma once
// (u, v) -> int32 value for vertex pairs, as one short linked list per u. Mesh
// vertices have a handful of incident edges, so a lookup walks a few entries of
// one array: several times faster than a hash map on MeshCNN-sized meshes, and
// deterministic. Callers choose the key: (min, max) for undirected edges,
// (from, to) for half-edges.
#include <cstdint>
#include <vector>

namespace geograd::mesh::detail {

class VertexPairMap {
 public:
  explicit VertexPairMap(int64_t num_vertices, int64_t expected = 0) : head_(static_cast<size_t>(num_vertices), -1) {
    entries_.reserve(static_cast<size_t>(expected));
  }
  // The value stored for (u, v), or -1.
  int32_t find(int32_t u, int32_t v) const {
    for (int32_t i = head_[u]; i >= 0; i = entries_[i].next) {
      if (entries_[i].other == v) return entries_[i].value;
    }
    return -1;
  }
  // Adds (u, v) -> value; the pair must not be present.
  void insert(int32_t u, int32_t v, int32_t value) {
    entries_.push_back({v, value, head_[u]});
    head_[u] = static_cast<int32_t>(entries_.size() - 1);
  }
  // Removes (u, v) if present (its slot is not reused).
  void erase(int32_t u, int32_t v) {
    for (int32_t* link = &head_[u]; *link >= 0; link = &entries_[*link].next) {
      if (entries_[*link].other == v) {
        *link = entries_[*link].next;
        return;
      }
    }
  }

 private:
  struct Entry {
    int32_t other, value, next;
  };
  std::vector<int32_t> head_;
  std::vector<Entry> entries_;
};

}  // namespace geograd::mesh::detail
