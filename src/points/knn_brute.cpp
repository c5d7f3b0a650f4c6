// Brute-force kNN through GEMM, blocked over queries. For a block of queries Q,
//   g(q, p) = |q|^2 - 2 q.p + |p|^2        (one GEMM per block: -2 Q P^T)
// is within beta = (4C + 16) u (|q|^2 + max_p |p|^2) of the directly computed
// distance (u = unit roundoff; a generous form of the usual dot-product bound).
// If tau is at least the k-th smallest g (a cheap upper bound, below), the true k
// nearest all have g <= tau + 2 beta, so re-scoring just those candidates directly
// gives the exact answer, self included at distance 0, whatever the rounding of
// the Gram trick.
#include <Eigen/Core>
#include <limits>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "geograd/core/parallel.h"
#include "knn_detail.h"

namespace geograd::points::detail {

namespace {

// Queries per block: the block's Gram rows stay near 1 MiB, so memory is bounded
// whatever N is.
int64_t query_block(int64_t n) { return std::clamp<int64_t>((int64_t{1} << 18) / std::max<int64_t>(n, 1), 8, 256); }

template <class T>
T squared_norm(const T* x, int64_t C) {
  T s = T(0);
  for (int64_t c = 0; c < C; ++c) s += x[c] * x[c];
  return s;
}

// True if any of g[0..kLane) is at most t: one vector comparison where the
// target has one, so the scan below skips a lane of values per test (nearly all
// lanes hold no candidate). GCC does not vectorise this reduction by itself.
constexpr int64_t kLane = 16;
template <class T>
inline bool any_at_most(const T* g, T t) {
  int hits = 0;
  for (int64_t c = 0; c < kLane; ++c) hits += g[c] <= t;
  return hits != 0;
}
#if defined(__AVX512F__)
template <>
inline bool any_at_most<float>(const float* g, float t) {
  return _mm512_cmp_ps_mask(_mm512_loadu_ps(g), _mm512_set1_ps(t), _CMP_LE_OQ) != 0;
}
#elif defined(__AVX__)
template <>
inline bool any_at_most<float>(const float* g, float t) {
  const __m256 v = _mm256_set1_ps(t);
  return _mm256_movemask_ps(_mm256_or_ps(_mm256_cmp_ps(_mm256_loadu_ps(g), v, _CMP_LE_OQ),
                                         _mm256_cmp_ps(_mm256_loadu_ps(g + 8), v, _CMP_LE_OQ))) != 0;
}
#endif

// An upper bound on the k-th smallest of g[0..n), cheap and usually tight: the
// minima of the L residue classes j mod L are L distinct entries, so the k-th
// smallest of them is at least the k-th smallest of all (exact when n < 2L).
// The class minima are one vectorised pass. A loose bound only admits more
// candidates to the direct re-scoring, never a wrong answer.
template <class T>
T kth_upper_bound(const T* g, int64_t n, int k, std::vector<T>& scratch) {
  const int64_t L = std::max<int64_t>(64, (3 * k + kLane - 1) / kLane * kLane);
  if (n < 2 * L) {
    scratch.assign(g, g + n);
  } else {
    scratch.assign(g, g + L);
    int64_t j = L;
    for (; j + L <= n; j += L)
      for (int64_t c = 0; c < L; ++c) scratch[c] = std::min(scratch[c], g[j + c]);
    for (int64_t c = 0; j + c < n; ++c) scratch[c] = std::min(scratch[c], g[j + c]);
  }
  std::nth_element(scratch.begin(), scratch.begin() + (k - 1), scratch.end());
  return scratch[k - 1];
}

// Appends to `out` the j in [0, n) with g[j] <= cut, in index order.
template <class T>
void collect_at_most(const T* g, int64_t n, T cut, std::vector<int32_t>& out) {
  out.clear();
  int64_t j = 0;
  for (; j + kLane <= n; j += kLane)
    if (any_at_most(g + j, cut))
      for (int64_t c = 0; c < kLane; ++c)
        if (g[j + c] <= cut) out.push_back(static_cast<int32_t>(j + c));
  for (; j < n; ++j)
    if (g[j] <= cut) out.push_back(static_cast<int32_t>(j));
}

// g = -2 Q P^T for one block (Q rows x C, P N x C, g rows x N), always in the
// input precision: kernels::gemm<float> may run in bfloat16 (the opt-in matmul
// precision), whose rounding the bound beta above does not cover. The same Eigen
// product kernels::gemm runs in float32, so the bits do not change.
template <class T>
void gram_block(const T* Q, const T* P, int64_t rows, int64_t N, int64_t C, T* g) {
  using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const Mat> q(Q, rows, C), p(P, N, C);
  Eigen::Map<Mat> out(g, rows, N);
  out.noalias() = T(-2) * q * p.transpose();
}

template <class T>
struct Scratch {
  std::vector<T> gram, row;
  std::vector<int32_t> candidates;
  std::vector<Scored<T>> scored;
};

template <class T>
Scratch<T>& scratch() {
  thread_local Scratch<T> s;
  return s;
}

}  // namespace

template <class T>
void knn_brute(const KnnCall<T>& c, int k, int32_t* idx, T* dist) {
  const int64_t Qb = query_block(c.N), blocks = (c.M + Qb - 1) / Qb;
  std::vector<T> pnorm(static_cast<size_t>(c.B * c.N));
  for (int64_t i = 0; i < c.B * c.N; ++i) pnorm[i] = squared_norm(c.p + i * c.C, c.C);
  std::vector<T> pmax(static_cast<size_t>(c.B), T(0));
  for (int64_t b = 0; b < c.B; ++b)
    pmax[b] = *std::max_element(pnorm.begin() + b * c.N, pnorm.begin() + (b + 1) * c.N);
  const T u = std::numeric_limits<T>::epsilon() / 2, beta_factor = T(4 * c.C + 16) * u;

  parallel_for(c.B * blocks, 1, [&](int64_t t0, int64_t t1) {
    Scratch<T>& s = scratch<T>();
    s.gram.resize(static_cast<size_t>(Qb * c.N));
    for (int64_t t = t0; t < t1; ++t) {
      const int64_t b = t / blocks, m0 = (t % blocks) * Qb, rows = std::min(c.M, m0 + Qb) - m0;
      const T* P = c.p + b * c.N * c.C;
      const T* Q = c.q + (b * c.M + m0) * c.C;
      const T* pn = pnorm.data() + b * c.N;
      gram_block(Q, P, rows, c.N, c.C, s.gram.data());
      for (int64_t r = 0; r < rows; ++r) {
        const T* q = Q + r * c.C;
        const T qn = squared_norm(q, c.C);
        T* g = s.gram.data() + r * c.N;
        for (int64_t j = 0; j < c.N; ++j) g[j] += qn + pn[j];
        const T cut = kth_upper_bound(g, c.N, k, s.row) + 2 * beta_factor * (qn + pmax[b]);
        collect_at_most(g, c.N, cut, s.candidates);
        const int64_t o = (b * c.M + m0 + r) * k;
        select_nearest(q, P, c.C, s.candidates, k, s.scored, idx + o, dist + o);
      }
    }
  });
}

template <class T>
void radius_brute(const KnnCall<T>& c, T r2, int max_out, int32_t* out) {
  parallel_for(c.B * c.M, 64, [&](int64_t t0, int64_t t1) {
    Scratch<T>& s = scratch<T>();
    s.candidates.resize(static_cast<size_t>(c.N));
    for (int64_t j = 0; j < c.N; ++j) s.candidates[j] = static_cast<int32_t>(j);
    for (int64_t t = t0; t < t1; ++t) {
      const int64_t b = t / std::max<int64_t>(c.M, 1);
      select_within(c.q + t * c.C, c.p + b * c.N * c.C, c.C, s.candidates, r2, max_out, s.scored,
                    out + t * max_out);
    }
  });
}

template void knn_brute<float>(const KnnCall<float>&, int, int32_t*, float*);
template void knn_brute<double>(const KnnCall<double>&, int, int32_t*, double*);
template void radius_brute<float>(const KnnCall<float>&, float, int, int32_t*);
template void radius_brute<double>(const KnnCall<double>&, double, int, int32_t*);

}  // namespace geograd::points::detail
