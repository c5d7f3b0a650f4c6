#pragma once
// Internals of the kNN backends (knn_brute.cpp, knn_kdtree.cpp): the raw view of
// one validated call, the direct distance both backends score with, and the final
// selection by (distance, index) that makes their results identical.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd::points::detail {

// Throws unless every value of the float tensor t is finite; rows are its last dim.
void check_finite(const Tensor& t, const char* op, const char* what);

// Row-major views: q (B, M, C), p (B, N, C); outputs (B, M, k).
template <class T>
struct KnnCall {
  const T* q;
  const T* p;
  int64_t B, M, N, C;
};

// sum_c (a_c - b_c)^2, accumulated in dimension order in T.
template <class T>
inline T direct_sqdist(const T* a, const T* b, int64_t C) {
  T s = T(0);
  for (int64_t c = 0; c < C; ++c) {
    const T d = a[c] - b[c];
    s += d * d;
  }
  return s;
}

template <class T>
using Scored = std::pair<T, int32_t>;  // (direct distance, point index): compared lexicographically

// scratch = (direct_sqdist(q, p_j), j) for the candidate ids j. Four candidates at
// a time, each still summed in dimension order (the same bits as direct_sqdist),
// so that four dependency chains overlap instead of one.
template <class T>
void score_candidates(const T* q, const T* p, int64_t C, const std::vector<int32_t>& candidates,
                      std::vector<Scored<T>>& scratch) {
  scratch.clear();
  const size_t m = candidates.size();
  size_t e = 0;
  for (; e + 4 <= m; e += 4) {
    const T *a = p + candidates[e] * C, *b = p + candidates[e + 1] * C, *c2 = p + candidates[e + 2] * C,
            *d = p + candidates[e + 3] * C;
    T sa = T(0), sb = T(0), sc = T(0), sd = T(0);
    for (int64_t c = 0; c < C; ++c) {
      const T x = q[c], da = x - a[c], db = x - b[c], dc = x - c2[c], dd = x - d[c];
      sa += da * da, sb += db * db, sc += dc * dc, sd += dd * dd;
    }
    scratch.emplace_back(sa, candidates[e]);
    scratch.emplace_back(sb, candidates[e + 1]);
    scratch.emplace_back(sc, candidates[e + 2]);
    scratch.emplace_back(sd, candidates[e + 3]);
  }
  for (; e < m; ++e) scratch.emplace_back(direct_sqdist(q, p + candidates[e] * C, C), candidates[e]);
}

// Re-scores the candidate point ids directly against query q and writes the k
// smallest by (distance, index) to idx / dist; the candidates must include the
// true k nearest (they are re-ranked, not trusted).
template <class T>
void select_nearest(const T* q, const T* p, int64_t C, const std::vector<int32_t>& candidates, int k,
                    std::vector<Scored<T>>& scratch, int32_t* idx, T* dist) {
  score_candidates(q, p, C, candidates, scratch);
  // The order is total (indices differ), so a full sort of a short list (usually
  // only a few more than k survive the cut) gives the same first k, cheaper.
  if (scratch.size() <= 2 * static_cast<size_t>(k)) std::sort(scratch.begin(), scratch.end());
  else std::partial_sort(scratch.begin(), scratch.begin() + k, scratch.end());
  for (int i = 0; i < k; ++i) idx[i] = scratch[i].second, dist[i] = scratch[i].first;
}

// Writes the candidates with direct distance < r2, nearest first (ties by index),
// at most max_out of them, and pads out to max_out with -1.
template <class T>
void select_within(const T* q, const T* p, int64_t C, const std::vector<int32_t>& candidates, T r2, int max_out,
                   std::vector<Scored<T>>& scratch, int32_t* out) {
  scratch.clear();
  for (const int32_t j : candidates)
    if (const T d = direct_sqdist(q, p + j * C, C); d < r2) scratch.emplace_back(d, j);
  const int n = static_cast<int>(std::min<size_t>(scratch.size(), static_cast<size_t>(max_out)));
  std::partial_sort(scratch.begin(), scratch.begin() + n, scratch.end());
  for (int i = 0; i < n; ++i) out[i] = scratch[i].second;
  std::fill(out + n, out + max_out, -1);
}

template <class T>
void knn_brute(const KnnCall<T>& c, int k, int32_t* idx, T* dist);
template <class T>
void knn_kdtree(const KnnCall<T>& c, int k, int32_t* idx, T* dist);
template <class T>
void radius_brute(const KnnCall<T>& c, T r2, int max_out, int32_t* out);
template <class T>
void radius_kdtree(const KnnCall<T>& c, T r2, int max_out, int32_t* out);

}  // namespace geograd::points::detail
