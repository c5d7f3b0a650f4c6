#pragma once
// Internal to mesh_pool: the rows of the reference's union matrix G (E x E,
// the identity at the start of a level), kept sparse. Uniting source into
// target adds row source to row target (so merges are transitive and an edge
// reached along two paths counts twice: G is unclamped). Only two things are
// ever read: the live rows, as sets (the clamped groups), and the column sums
// over all rows, dead ones included (the unpooling "occurrences"). A source row
// is final when it is united (it dies right after), so the column sums can be
// kept up to date at each union instead of keeping dead rows.
#include <cstdint>
#include <utility>
#include <vector>

namespace geograd::mesh::detail {

class UnionRows {
 public:
  using Entry = std::pair<int32_t, int64_t>;  // (original edge, multiplicity)

  explicit UnionRows(int64_t n) : rows_(static_cast<size_t>(n)), occurrences_(static_cast<size_t>(n), 1.0) {}

  void unite(int32_t source, int32_t target) {
    const std::vector<Entry>& src = touch(source);
    const std::vector<Entry>& dst = touch(target);
    merged_.clear();
    size_t i = 0, j = 0;
    while (i < src.size() || j < dst.size()) {
      if (j == dst.size() || (i < src.size() && src[i].first < dst[j].first)) {
        merged_.push_back(src[i++]);
      } else if (i == src.size() || dst[j].first < src[i].first) {
        merged_.push_back(dst[j++]);
      } else {
        merged_.emplace_back(src[i].first, src[i].second + dst[j].second);
        ++i, ++j;
      }
    }
    for (const Entry& s : src) occurrences_[s.first] += static_cast<double>(s.second);
    rows_[target].swap(merged_);
  }

  // Row r's original edges, ascending (row r of clamp(G, 0, 1) as a set).
  template <class F>
  void for_each_in_group(int32_t r, const F& f) const {
    if (rows_[r].empty()) return f(r);  // never touched: the identity row
    for (const Entry& e : rows_[r]) f(e.first);
  }

  const std::vector<double>& occurrences() const { return occurrences_; }

 private:
  std::vector<Entry>& touch(int32_t r) {
    if (rows_[r].empty()) rows_[r].emplace_back(r, 1);
    return rows_[r];
  }

  std::vector<std::vector<Entry>> rows_;  // empty = identity row, not yet touched
  std::vector<double> occurrences_;
  std::vector<Entry> merged_;  // scratch, swapped with the target row
};

}  // namespace geograd::mesh::detail
