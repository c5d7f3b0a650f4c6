// The AMX bfloat16 GEMM. Built with -mamx-tile -mamx-bf16 -mavx512bf16 on this file
// only, and it includes only C headers and intrinsics: no inline C++ library
// function compiled with those flags can be picked by the linker for code that runs
// on other CPUs (check: nm shows no weak symbols in its object).
//
// Scheme (GotoBLAS-style): for each k block (KB deep) and column panel of op(B) (NC
// wide), op(B) is packed once into VNNI tiles (16 k-pairs x 16 columns x 2); op(A)
// is packed into row-major tiles (16 rows x 32 k), all of it once per k block when
// it is short, else one row panel (MC high) at a time. Each 32 x 32 block of C is
// one 2 x 2 tile step per 32 of k: tiles 0-3 accumulate C, 4-5 hold A, 6-7 hold B,
// 16 x 16 x 32 per TDPBF16PS. Edges are zero-padded in the packed tiles and masked
// on the store. Every element's sum runs over k in order, so with alpha == 1 and
// beta 0 or 1 the result does not depend on the blocking, nor on how callers split
// m or n.
#include <immintrin.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "gemm_bf16_amx.h"

namespace geograd::amx {

namespace {

constexpr int64_t kTile = 16 * 32;  // bf16 elements in one 16 x 64-byte tile
// k is cut into equal blocks of at most kMaxKB: the packed B panel (KB x NC) and A
// panel (MC x KB) stay in L2 (2 MB per core here), and so does the C block (MC x NC)
// that the sub-blocks of at most kMaxKC accumulate into; a 32-column B strip of one
// sub-block (32 x KC) stays in L1. Long k (weight gradients) takes several KB blocks,
// each one more pass over C.
constexpr int64_t kMaxKB = 2048;
constexpr int64_t kMaxKC = 384;
constexpr int64_t kBPanelBytes = 1 << 20;
constexpr int64_t kAPanelBytes = 256 << 10;
constexpr int64_t kAWholeBytes = 768 << 10;

int64_t round_up(int64_t x, int64_t q) { return (x + q - 1) / q * q; }
int64_t min64(int64_t a, int64_t b) { return a < b ? a : b; }
int64_t clamp64(int64_t x, int64_t lo, int64_t hi) { return x < lo ? lo : x > hi ? hi : x; }

// ---- tile configuration, once per thread ----------------------------------
struct alignas(64) TileConfig {
  uint8_t palette = 1, start_row = 0, reserved[14] = {};
  uint16_t colsb[16] = {};
  uint8_t rows[16] = {};
};
thread_local bool tiles_configured = false;

void configure_tiles() {
  if (tiles_configured) return;
  TileConfig cfg;
  for (int t = 0; t < 8; ++t) {
    cfg.colsb[t] = 64;
    cfg.rows[t] = 16;
  }
  _tile_loadconfig(&cfg);
  tiles_configured = true;
}

// ---- packing ----------------------------------------------------------------
__mmask16 mask16(int64_t valid) { return valid >= 16 ? 0xFFFF : static_cast<__mmask16>((1u << valid) - 1); }

// valid (1..) floats from p, zeros after.
__m512 load16(const float* p, int64_t valid) {
  return valid <= 0 ? _mm512_setzero_ps() : _mm512_maskz_loadu_ps(mask16(valid), p);
}

// 32 contiguous floats (valid of them) -> 32 bf16 in order.
__m512i contig32(const float* p, int64_t valid) {
  const __m512 lo = load16(p, valid), hi = load16(p + 16, valid - 16);
  return (__m512i)(_mm512_cvtne2ps_pbh(hi, lo));
}

// Two lines of 16 floats (p1 may be null: zeros) -> 16 pairs (p0[c], p1[c]).
__m512i pair16(const float* p0, const float* p1, int64_t valid) {
  alignas(64) static const uint16_t interleave[32] = {0, 16, 1, 17, 2,  18, 3,  19, 4,  20, 5,  21, 6,  22, 7,  23,
                                                      8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31};
  const __m512 lo = load16(p0, valid), hi = p1 ? load16(p1, valid) : _mm512_setzero_ps();
  const __m512i v = (__m512i)(_mm512_cvtne2ps_pbh(hi, lo));
  return _mm512_permutexvar_epi16(_mm512_load_si512(interleave), v);
}

// GCC 12's _mm512_undefined_epi32 trips -Wuninitialized when these shuffles are
// built without -march (GCC bug 105593); the value is never read.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
// In-place transpose of a 16 x 16 matrix of 32-bit elements (one row per register).
void transpose16(__m512i r[16]) {
  __m512i t[16];
  for (int i = 0; i < 16; i += 2) {
    t[i] = _mm512_unpacklo_epi32(r[i], r[i + 1]);
    t[i + 1] = _mm512_unpackhi_epi32(r[i], r[i + 1]);
  }
  __m512i u[4][4];  // u[g][j], lane L: column 4L + j of rows 4g .. 4g+3
  for (int g = 0; g < 4; ++g) {
    u[g][0] = _mm512_unpacklo_epi64(t[4 * g], t[4 * g + 2]);
    u[g][1] = _mm512_unpackhi_epi64(t[4 * g], t[4 * g + 2]);
    u[g][2] = _mm512_unpacklo_epi64(t[4 * g + 1], t[4 * g + 3]);
    u[g][3] = _mm512_unpackhi_epi64(t[4 * g + 1], t[4 * g + 3]);
  }
  for (int j = 0; j < 4; ++j) {
    const __m512i lo01 = _mm512_shuffle_i32x4(u[0][j], u[1][j], 0x44);  // lanes 0, 1 of each
    const __m512i hi01 = _mm512_shuffle_i32x4(u[0][j], u[1][j], 0xEE);  // lanes 2, 3 of each
    const __m512i lo23 = _mm512_shuffle_i32x4(u[2][j], u[3][j], 0x44);
    const __m512i hi23 = _mm512_shuffle_i32x4(u[2][j], u[3][j], 0xEE);
    r[j] = _mm512_shuffle_i32x4(lo01, lo23, 0x88);
    r[4 + j] = _mm512_shuffle_i32x4(lo01, lo23, 0xDD);
    r[8 + j] = _mm512_shuffle_i32x4(hi01, hi23, 0x88);
    r[12 + j] = _mm512_shuffle_i32x4(hi01, hi23, 0xDD);
  }
}
#pragma GCC diagnostic pop

// Transposes tiles [0, count) at dst, stride apart, as 16 x 16 32-bit matrices.
void transpose_tiles(uint16_t* dst, int64_t count, int64_t stride) {
  for (int64_t t = 0; t < count; ++t) {
    uint16_t* tile = dst + t * stride;
    __m512i r[16];
    for (int l = 0; l < 16; ++l) r[l] = _mm512_load_si512(tile + 32 * l);
    transpose16(r);
    for (int l = 0; l < 16; ++l) _mm512_store_si512(tile + 32 * l, r[l]);
  }
}

// Packs outer_tiles x k_tiles tiles of a stored fp32 matrix (row stride ld), tile
// (o, kt) at dst + (o * k_tiles + kt) * kTile, 16 lines of 64 bytes each:
//   contig: line l of tile (o, kt) = bf16 of stored row 16 o + l, floats 32 kt ..;
//   pairs:  line l of tile (o, kt) = stored rows 32 kt + 2 l and + 1, floats 16 o ..,
//           interleaved (VNNI).
// outer_valid rows (contig) / floats (pairs) along the outer index exist, k_valid
// floats (contig) / rows (pairs) along k; the rest is zero. transpose: each tile is
// transposed as a 16 x 16 32-bit matrix afterwards. Source rows are read start to
// end, one (or a pair) at a time, so the prefetcher sees one or two streams.
void pack_panel(uint16_t* dst, int64_t outer_tiles, int64_t k_tiles, const float* src, int64_t ld, bool pairs,
                int64_t outer_valid, int64_t k_valid, bool transpose) {
  auto line = [&](int64_t o, int64_t kt, int l) { return dst + (o * k_tiles + kt) * kTile + 32 * l; };
  const __m512i zero = _mm512_setzero_si512();
  if (!pairs) {
    for (int64_t o = 0; o < outer_tiles; ++o) {
      for (int l = 0; l < 16; ++l) {
        const int64_t row = 16 * o + l;
        for (int64_t kt = 0; kt < k_tiles; ++kt) {
          const __m512i v = row < outer_valid ? contig32(src + row * ld + 32 * kt, k_valid - 32 * kt) : zero;
          _mm512_store_si512(line(o, kt, l), v);
        }
      }
      if (transpose) transpose_tiles(line(o, 0, 0), k_tiles, kTile);
    }
    return;
  }
  for (int64_t kt = 0; kt < k_tiles; ++kt) {
    for (int l = 0; l < 16; ++l) {
      const int64_t r0 = 32 * kt + 2 * l;
      const float* p0 = r0 < k_valid ? src + r0 * ld : nullptr;
      const float* p1 = r0 + 1 < k_valid ? src + (r0 + 1) * ld : nullptr;
      for (int64_t o = 0; o < outer_tiles; ++o) {
        const int64_t valid = outer_valid - 16 * o;
        const __m512i v = p0 && valid > 0 ? pair16(p0 + 16 * o, p1 ? p1 + 16 * o : nullptr, valid) : zero;
        _mm512_store_si512(line(o, kt, l), v);
      }
    }
    if (transpose) transpose_tiles(line(0, kt, 0), outer_tiles, k_tiles * kTile);
  }
}

// Rows [i0, i_end) x k [p0, p_end) of op(A) -> tiles [row tile][k tile], row tiles
// padded to a multiple of 2 (32 rows).
void pack_a(bool trans, const float* a, int64_t lda, int64_t i0, int64_t i_end, int64_t p0, int64_t p_end,
            uint16_t* dst) {
  const int64_t row_tiles = round_up(i_end - i0, 32) / 16, k_tiles = round_up(p_end - p0, 32) / 32;
  if (!trans) pack_panel(dst, row_tiles, k_tiles, a + i0 * lda + p0, lda, false, i_end - i0, p_end - p0, false);
  else pack_panel(dst, row_tiles, k_tiles, a + p0 * lda + i0, lda, true, i_end - i0, p_end - p0, true);
}

// k [p0, p_end) x columns [j0, j_end) of op(B) -> VNNI tiles [column tile][k tile],
// column tiles padded to a multiple of 2 (32 columns).
void pack_b(bool trans, const float* b, int64_t ldb, int64_t j0, int64_t j_end, int64_t p0, int64_t p_end,
            uint16_t* dst) {
  const int64_t col_tiles = round_up(j_end - j0, 32) / 16, k_tiles = round_up(p_end - p0, 32) / 32;
  if (!trans) pack_panel(dst, col_tiles, k_tiles, b + p0 * ldb + j0, ldb, true, j_end - j0, p_end - p0, false);
  else pack_panel(dst, col_tiles, k_tiles, b + j0 * ldb + p0, ldb, false, j_end - j0, p_end - p0, true);
}

// ---- the 32 x 32 block --------------------------------------------------------
// How a block meets C. direct: C = acc, where acc starts from C (load_c) or from 0;
// otherwise C = alpha * acc + beta * C (beta == 0: C is not read).
struct Store {
  bool load_c, direct;
  float alpha, beta;
};

// Copies rows x cols (at most 32 x 32) of src (row stride lds) to dst (stride ldd).
void copy_block(float* dst, int64_t ldd, const float* src, int64_t lds, int64_t rows, int64_t cols) {
  for (int64_t i = 0; i < rows; ++i) {
    _mm512_mask_storeu_ps(dst + i * ldd, mask16(cols), load16(src + i * lds, cols));
    if (cols > 16) _mm512_mask_storeu_ps(dst + i * ldd + 16, mask16(cols - 16), load16(src + i * lds + 16, cols - 16));
  }
}

// C block (rows x cols <= 32 x 32) from k_tiles tiles of two A strips (a0, and a0 +
// strip) and two B strips (b0, b0 + strip).
void block_32x32(const uint16_t* a0, const uint16_t* b0, int64_t strip, int64_t k_tiles, float* c, int64_t ldc,
                 int64_t rows, int64_t cols, const Store& s) {
  alignas(64) float acc[32 * 32];  // the block via memory, for edges and alpha/beta
  const bool full = rows == 32 && cols == 32;
  const uint16_t* a1 = a0 + strip;
  const uint16_t* b1 = b0 + strip;
  if (s.load_c) {
    const float* src = c;
    int64_t ld = ldc;
    if (!full) {
      std::memset(acc, 0, sizeof acc);
      copy_block(acc, 32, c, ldc, rows, cols);
      src = acc;
      ld = 32;
    }
    _tile_loadd(0, src, ld * 4);
    _tile_loadd(1, src + 16, ld * 4);
    _tile_loadd(2, src + 16 * ld, ld * 4);
    _tile_loadd(3, src + 16 * ld + 16, ld * 4);
  } else {
    _tile_zero(0);
    _tile_zero(1);
    _tile_zero(2);
    _tile_zero(3);
  }
  for (int64_t kt = 0; kt < k_tiles; ++kt) {
    // Each product issued as soon as its operands are loaded.
    _tile_loadd(4, a0 + kt * kTile, 64);
    _tile_loadd(6, b0 + kt * kTile, 64);
    _tile_dpbf16ps(0, 4, 6);
    _tile_loadd(7, b1 + kt * kTile, 64);
    _tile_dpbf16ps(1, 4, 7);
    _tile_loadd(5, a1 + kt * kTile, 64);
    _tile_dpbf16ps(2, 5, 6);
    _tile_dpbf16ps(3, 5, 7);
  }
  if (s.direct && full) {
    _tile_stored(0, c, ldc * 4);
    _tile_stored(1, c + 16, ldc * 4);
    _tile_stored(2, c + 16 * ldc, ldc * 4);
    _tile_stored(3, c + 16 * ldc + 16, ldc * 4);
    return;
  }
  _tile_stored(0, acc, 128);
  _tile_stored(1, acc + 16, 128);
  _tile_stored(2, acc + 16 * 32, 128);
  _tile_stored(3, acc + 16 * 32 + 16, 128);
  if (s.direct) {
    copy_block(c, ldc, acc, 32, rows, cols);
    return;
  }
  const __m512 alpha = _mm512_set1_ps(s.alpha), beta = _mm512_set1_ps(s.beta);
  for (int64_t i = 0; i < rows; ++i) {
    for (int64_t h = 0; h < cols; h += 16) {
      const __mmask16 mk = mask16(cols - h);
      float* ci = c + i * ldc + h;
      __m512 v = _mm512_mul_ps(alpha, _mm512_load_ps(acc + i * 32 + h));
      if (s.beta != 0.f) v = _mm512_fmadd_ps(beta, _mm512_maskz_loadu_ps(mk, ci), v);
      _mm512_mask_storeu_ps(ci, mk, v);
    }
  }
}

// ---- workspace: thread-local, grown on demand, reused across calls -------------
struct Workspace {
  uint16_t* p = nullptr;
  int64_t capacity = 0;  // elements
  ~Workspace() { std::free(p); }
  uint16_t* get(int64_t elems) {
    if (elems > capacity) {
      std::free(p);
      const int64_t bytes = round_up(elems * 2, 64);
      p = static_cast<uint16_t*>(std::aligned_alloc(64, static_cast<size_t>(bytes)));
      capacity = p ? elems : 0;
      if (!p) out_of_memory(bytes);
    }
    return p;
  }
};
thread_local Workspace a_space, b_space;

}  // namespace

bool request_tile_permission() {
  constexpr long kArchReqXcompPerm = 0x1023, kXfeatureXtiledata = 18;
  return syscall(SYS_arch_prctl, kArchReqXcompPerm, kXfeatureXtiledata) == 0;
}

namespace {
// How op(B) is cut: k blocks of kb (a multiple of 32), column panels of nc. A
// function of (k, n) alone, so B can be packed once for products of any m.
struct BBlocking {
  int64_t kb, nc, k_blocks, n_panels;
  BBlocking(int64_t k, int64_t n) {
    const int64_t max_blocks = (round_up(k, 32) + kMaxKB - 1) / kMaxKB;
    kb = round_up((k + max_blocks - 1) / max_blocks, 32);
    nc = clamp64(kBPanelBytes / (2 * kb) / 32 * 32, 32, round_up(n, 32));
    k_blocks = (k + kb - 1) / kb;
    n_panels = (n + nc - 1) / nc;
  }
  int64_t panel_offset(int64_t pc, int64_t jc) const { return (pc / kb * n_panels + jc / nc) * nc * kb; }
};
}  // namespace

int64_t packed_b_elems(int64_t k, int64_t n) {
  const BBlocking bb(k, n);
  return bb.k_blocks * bb.n_panels * bb.nc * bb.kb;
}

void pack_b_whole(bool trans_b, const float* b, int64_t ldb, int64_t k, int64_t n, uint16_t* dst) {
  const BBlocking bb(k, n);
  for (int64_t pc = 0; pc < k; pc += bb.kb)
    for (int64_t jc = 0; jc < n; jc += bb.nc)
      pack_b(trans_b, b, ldb, jc, min64(n, jc + bb.nc), pc, min64(k, pc + bb.kb), dst + bb.panel_offset(pc, jc));
}

void gemm(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, float alpha, const float* a, int64_t lda,
          const float* b, int64_t ldb, float beta, float* c, int64_t ldc, const uint16_t* packed_b) {
  configure_tiles();
  const BBlocking bb(k, n);
  const int64_t kb = bb.kb, nc = bb.nc;
  // All of op(A)'s rows packed once per k block when that fits in L2 beside the B
  // panel (short A: weight gradients, MLP layers), else one row panel at a time.
  const bool a_whole = round_up(m, 32) * kb * 2 <= kAWholeBytes;
  const int64_t mc = a_whole ? round_up(m, 32) : clamp64(kAPanelBytes / (2 * kb) / 32 * 32, 32, round_up(m, 32));
  uint16_t* bp = packed_b ? nullptr : b_space.get(nc * kb);
  uint16_t* ap = a_space.get(mc * kb);
  for (int64_t pc = 0; pc < k; pc += kb) {
    const int64_t p_end = min64(k, pc + kb), k_tiles = round_up(p_end - pc, 32) / 32;
    const int64_t strip = k_tiles * kTile;  // one 16-row (A) or 16-column (B) strip of a panel
    const int64_t subs = (32 * k_tiles + kMaxKC - 1) / kMaxKC;
    if (a_whole) pack_a(trans_a, a, lda, 0, m, pc, p_end, ap);
    for (int64_t jc = 0; jc < n; jc += nc) {
      const int64_t j_end = min64(n, jc + nc);
      const uint16_t* panel = packed_b ? packed_b + bb.panel_offset(pc, jc) : bp;
      if (!packed_b) pack_b(trans_b, b, ldb, jc, j_end, pc, p_end, bp);
      for (int64_t ic = 0; ic < m; ic += mc) {
        const int64_t i_end = min64(m, ic + mc);
        if (!a_whole) pack_a(trans_a, a, lda, ic, i_end, pc, p_end, ap);
        for (int64_t sub = 0; sub < subs; ++sub) {
          const int64_t kt0 = k_tiles * sub / subs, kt1 = k_tiles * (sub + 1) / subs;
          const bool first = pc == 0 && sub == 0;
          // alpha == 1: C itself holds the running sum (exact between sub-blocks).
          Store s{false, false, alpha, first ? beta : 1.f};
          if (alpha == 1.f && (!first || beta == 0.f || beta == 1.f)) s = {!(first && beta == 0.f), true, 1.f, 1.f};
          for (int64_t jr = jc; jr < j_end; jr += 32) {
            const uint16_t* bs = panel + (jr - jc) / 16 * strip + kt0 * kTile;
            for (int64_t ir = ic; ir < i_end; ir += 32) {
              block_32x32(ap + (ir - ic) / 16 * strip + kt0 * kTile, bs, strip, kt1 - kt0, c + ir * ldc + jr, ldc,
                          min64(32, i_end - ir), min64(32, j_end - jr), s);
            }
          }
        }
      }
    }
  }
}

void round_to_bf16(const float* x, uint16_t* y, int64_t n) {
  for (int64_t i = 0; i < n; i += 16) {
    const __mmask16 mk = mask16(n - i);
    const __m256bh v = _mm512_cvtneps_pbh(_mm512_maskz_loadu_ps(mk, x + i));
    _mm256_mask_storeu_epi16(y + i, mk, (__m256i)(v));
  }
}

}  // namespace geograd::amx
