#pragma once
// Shape of a contiguous row-major tensor, rank 0 to 6, stored inline.
#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "geograd/core/error.h"

namespace geograd {

class Shape {
 public:
  static constexpr int kMaxRank = 6;

  Shape() = default;
  Shape(std::initializer_list<int64_t> dims) { assign(dims.begin(), dims.end()); }
  explicit Shape(const std::vector<int64_t>& dims) { assign(dims.begin(), dims.end()); }

  int rank() const { return rank_; }
  int64_t operator[](int i) const { return d_[i]; }
  int64_t& operator[](int i) { return d_[i]; }
  // Size of dim i, negative i counting from the end.
  int64_t at(int i) const { return d_[wrap_dim(i)]; }
  int64_t numel() const {
    int64_t n = 1;
    for (int i = 0; i < rank_; ++i) n *= d_[i];
    return n;
  }
  int wrap_dim(int dim) const {
    const int d = dim < 0 ? dim + rank_ : dim;
    GEOGRAD_CHECK_SHAPE(d >= 0 && d < rank_, "dimension ", dim, " out of range for shape ", str());
    return d;
  }
  // Product of dims [begin, end).
  int64_t prod(int begin, int end) const {
    int64_t n = 1;
    for (int i = begin; i < end; ++i) n *= d_[i];
    return n;
  }
  std::vector<int64_t> vec() const { return {d_.begin(), d_.begin() + rank_}; }
  void push_back(int64_t v) {
    GEOGRAD_CHECK_SHAPE(rank_ < kMaxRank, "tensor rank above ", kMaxRank);
    d_[rank_++] = v;
  }
  bool operator==(const Shape& o) const {
    if (rank_ != o.rank_) return false;
    for (int i = 0; i < rank_; ++i)
      if (d_[i] != o.d_[i]) return false;
    return true;
  }
  bool operator!=(const Shape& o) const { return !(*this == o); }
  std::string str() const {
    std::string s = "(";
    for (int i = 0; i < rank_; ++i) s += (i ? ", " : "") + std::to_string(d_[i]);
    return s + ")";
  }

 private:
  template <class It>
  void assign(It b, It e) {
    for (; b != e; ++b) {
      GEOGRAD_CHECK_SHAPE(*b >= 0, "negative dimension ", *b);
      push_back(*b);
    }
  }
  std::array<int64_t, kMaxRank> d_{};
  int rank_ = 0;
};

// NumPy broadcasting of two shapes; throws naming `op` and both shapes.
Shape broadcast_shapes(const Shape& a, const Shape& b, const char* op);

}  // namespace geograd
