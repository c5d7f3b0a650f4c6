// kd-tree kNN and radius search through FLANN's KDTreeSingleIndex (exact: one
// tree, eps = 0, every branch that may hold a closer point is visited).
// FLANN breaks ties arbitrarily and scores with its own summation order, so its
// answer is only a candidate set: k + 1 neighbours are asked for, and when the
// (k+1)-th is within rounding of the k-th (a tie at the boundary, e.g. duplicated
// points) every point within that distance is collected by a radius search.
// The candidates are then re-scored and ranked by (distance, index) exactly like
// the brute force, so the two backends agree bitwise.
#include <flann/flann.hpp>

#include <limits>
#include <memory>
#include <vector>

#include "geograd/core/parallel.h"
#include "knn_detail.h"

namespace geograd::points::detail {

namespace {

template <class T>
using Tree = flann::KDTreeSingleIndex<flann::L2<T>>;

template <class T>
std::unique_ptr<Tree<T>> build_tree(const T* p, int64_t N, int64_t C) {
  flann::Matrix<T> data(const_cast<T*>(p), static_cast<size_t>(N), static_cast<size_t>(C));
  auto tree = std::make_unique<Tree<T>>(data, flann::KDTreeSingleIndexParams(10, true));
  tree->buildIndex();
  return tree;
}

// Relative slack between two summation orders of the same squared distance.
template <class T>
T rounding_slack(int64_t C) {
  return T(8 * (C + 4)) * std::numeric_limits<T>::epsilon();
}

template <class T>
void radius_candidates(const Tree<T>& tree, const T* q, T r2, std::vector<int32_t>& out) {
  flann::RadiusResultSet<T> rs(r2);
  tree.findNeighbors(rs, q, flann::SearchParams(-1, 0.0f, false));
  std::vector<size_t> ids(rs.size());
  std::vector<T> d(rs.size());
  if (!ids.empty()) rs.copy(ids.data(), d.data(), ids.size(), false);
  out.assign(ids.begin(), ids.end());
}

// Runs per_query(tree, batch, query) over every query, building one tree per
// cloud: parallel over clouds when there are enough of them, else over queries.
template <class T, class F>
void for_each_query(const KnnCall<T>& c, const F& per_query) {
  const auto run_cloud = [&](int64_t b, bool parallel_queries) {
    const auto tree = build_tree(c.p + b * c.N * c.C, c.N, c.C);
    const auto body = [&](int64_t m0, int64_t m1) {
      for (int64_t m = m0; m < m1; ++m) per_query(*tree, b, m);
    };
    if (parallel_queries) parallel_for(c.M, 64, body);
    else body(0, c.M);
  };
  if (c.B >= num_threads()) {
    parallel_for(c.B, 1, [&](int64_t b0, int64_t b1) {
      for (int64_t b = b0; b < b1; ++b) run_cloud(b, false);
    });
  } else {
    for (int64_t b = 0; b < c.B; ++b) run_cloud(b, true);
  }
}

}  // namespace

template <class T>
void knn_kdtree(const KnnCall<T>& c, int k, int32_t* idx, T* dist) {
  const int ask = static_cast<int>(std::min<int64_t>(k + 1, c.N));
  const T slack = rounding_slack<T>(c.C);
  for_each_query(c, [&](const Tree<T>& tree, int64_t b, int64_t m) {
    thread_local std::vector<int32_t> candidates;
    thread_local std::vector<Scored<T>> scored;
    const T* q = c.q + (b * c.M + m) * c.C;
    const T* P = c.p + b * c.N * c.C;
    flann::KNNSimpleResultSet<T> rs(static_cast<size_t>(ask));
    tree.findNeighbors(rs, q, flann::SearchParams(-1, 0.0f, true));
    std::vector<size_t> ids(ask);
    std::vector<T> d(ask);
    rs.copy(ids.data(), d.data(), ask, true);
    const T dk = d[k - 1];
    if (ask > k && d[k] <= dk * (1 + slack) + std::numeric_limits<T>::min()) {
      radius_candidates(tree, q, T(dk * (1 + 2 * slack) + 2 * std::numeric_limits<T>::min()), candidates);
    } else {
      candidates.assign(ids.begin(), ids.begin() + (ask > k ? k : ask));
    }
    select_nearest(q, P, c.C, candidates, k, scored, idx + (b * c.M + m) * k, dist + (b * c.M + m) * k);
  });
}

template <class T>
void radius_kdtree(const KnnCall<T>& c, T r2, int max_out, int32_t* out) {
  const T inflated = r2 * (1 + 2 * rounding_slack<T>(c.C));
  for_each_query(c, [&](const Tree<T>& tree, int64_t b, int64_t m) {
    thread_local std::vector<int32_t> candidates;
    thread_local std::vector<Scored<T>> scored;
    const T* q = c.q + (b * c.M + m) * c.C;
    radius_candidates(tree, q, inflated, candidates);
    select_within(q, c.p + b * c.N * c.C, c.C, candidates, r2, max_out, scored, out + (b * c.M + m) * max_out);
  });
}

template void knn_kdtree<float>(const KnnCall<float>&, int, int32_t*, float*);
template void knn_kdtree<double>(const KnnCall<double>&, int, int32_t*, double*);
template void radius_kdtree<float>(const KnnCall<float>&, float, int, int32_t*);
template void radius_kdtree<double>(const KnnCall<double>&, double, int, int32_t*);

}  // namespace geograd::points::detail
