// The body of the small-matrix kernels of gemm.h, included by gemm_avx512.cc, gemm_avx2.cc and
// gemm_generic.cc, each compiled for its instruction set into its own namespace
// (SPOTTER_GEMM_NS). Register blocking: up to SPOTTER_GEMM_MV vectors of SPOTTER_GEMM_W floats
// down the rows times SPOTTER_GEMM_NR columns stay in registers while the inner dimension runs.
//
// Nothing here may be an inline function or template visible to other translation units (no
// std:: or Eigen templates): those would be merged across the instruction-set variants by the
// linker, and a baseline caller could end up in AVX-512 code.

namespace spotter::agents::common::SPOTTER_GEMM_NS {
namespace {

constexpr int kW = SPOTTER_GEMM_W;  // floats per vector register
typedef float VF __attribute__((vector_size(4 * SPOTTER_GEMM_W)));
typedef float VFU __attribute__((vector_size(4 * SPOTTER_GEMM_W), aligned(4)));  // unaligned

inline __attribute__((always_inline)) VF Load(const float* p) {
  return *reinterpret_cast<const VFU*>(p);
}
inline __attribute__((always_inline)) void Store(float* p, VF v) { *reinterpret_cast<VFU*>(p) = v; }
inline __attribute__((always_inline)) VF Splat(float x) { return VF{} + x; }

/// The sum of the lanes, as a fixed tree (halves added until one lane is left).
inline __attribute__((always_inline)) float HorizontalSum(VF v) {
#if SPOTTER_GEMM_W == 16
  typedef float V8 __attribute__((vector_size(32)));
  typedef float V4 __attribute__((vector_size(16)));
  const V8 h8 = __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7) +
                __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15);
  const V4 h4 =
      __builtin_shufflevector(h8, h8, 0, 1, 2, 3) + __builtin_shufflevector(h8, h8, 4, 5, 6, 7);
#elif SPOTTER_GEMM_W == 8
  typedef float V4 __attribute__((vector_size(16)));
  const V4 h4 =
      __builtin_shufflevector(v, v, 0, 1, 2, 3) + __builtin_shufflevector(v, v, 4, 5, 6, 7);
#else
  const VF h4 = v;
#endif
  return (h4[0] + h4[2]) + (h4[1] + h4[3]);
}

/// One register block: rows [kW MV), columns [NR) of C (see GemmArgs in gemm.h).
template <int MV, int NR>
inline __attribute__((always_inline)) void Block(const GemmArgs& g, long r0, long c0) {
  VF acc[NR][MV];
#pragma GCC unroll 8
  for (int c = 0; c < NR; ++c) {
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) acc[c][v] = g.bias ? Load(g.bias + r0 + kW * v) : VF{};
  }
  const float* a = g.a + r0;
  const float* b = g.b + c0 * g.b_col;
  for (long p = 0; p < g.k; ++p) {
    VF av[MV];
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) av[v] = Load(a + kW * v);
#pragma GCC unroll 8
    for (int c = 0; c < NR; ++c) {
      const float bv = b[c * g.b_col];
#pragma GCC unroll 4
      for (int v = 0; v < MV; ++v) acc[c][v] += av[v] * bv;
    }
    a += g.lda;
    b += g.b_row;
  }
#pragma GCC unroll 8
  for (int c = 0; c < NR; ++c) {
    float* out = g.c + r0 + (c0 + c) * g.ldc;
#pragma GCC unroll 4
    for (int v = 0; v < MV; ++v) {
      VF s = acc[c][v];
      if (g.relu) s = s > 0.0f ? s : VF{};
      if (g.mask) {
        const VF h = Load(g.mask + r0 + kW * v + (c0 + c) * g.ldm);
        s = h > 0.0f ? s : VF{};
      }
      if (g.accumulate) s += Load(out + kW * v);
      Store(out + kW * v, s);
    }
  }
}

/// Rows [r0, r0 + kW MV) over all columns, NR at a time, then the remaining columns.
template <int MV>
void Rows(const GemmArgs& g, long r0) {
  long c0 = 0;
  constexpr int kNr = SPOTTER_GEMM_NR;
  for (; c0 + kNr <= g.n; c0 += kNr) Block<MV, kNr>(g, r0, c0);
  switch (g.n - c0) {
    case 0:
      break;
#if SPOTTER_GEMM_NR > 5
    case 5:
      Block<MV, 5>(g, r0, c0);
      break;
#endif
#if SPOTTER_GEMM_NR > 4
    case 4:
      Block<MV, 4>(g, r0, c0);
      break;
#endif
#if SPOTTER_GEMM_NR > 3
    case 3:
      Block<MV, 3>(g, r0, c0);
      break;
#endif
#if SPOTTER_GEMM_NR > 2
    case 2:
      Block<MV, 2>(g, r0, c0);
      break;
#endif
    default:
      for (; c0 < g.n; ++c0) Block<MV, 1>(g, r0, c0);
  }
}

/// The rows past the last multiple of kW, one at a time.
void TailRows(const GemmArgs& g, long r0) {
  for (long c = 0; c < g.n; ++c) {
    for (long r = r0; r < g.m; ++r) {
      float s = g.bias ? g.bias[r] : 0.0f;
      const float* a = g.a + r;
      const float* b = g.b + c * g.b_col;
      for (long p = 0; p < g.k; ++p) s += a[p * g.lda] * b[p * g.b_row];
      if (g.relu) s = s > 0.0f ? s : 0.0f;
      if (g.mask && !(g.mask[r + c * g.ldm] > 0.0f)) s = 0.0f;
      float* out = g.c + r + c * g.ldc;
      *out = g.accumulate ? *out + s : s;
    }
  }
}

}  // namespace

void Gemm(const GemmArgs& g) {
  long r0 = 0;
#if SPOTTER_GEMM_MV >= 4
  for (; r0 + 4 * kW <= g.m; r0 += 4 * kW) Rows<4>(g, r0);
#endif
#if SPOTTER_GEMM_MV >= 2
  for (; r0 + 2 * kW <= g.m; r0 += 2 * kW) Rows<2>(g, r0);
#endif
  for (; r0 + kW <= g.m; r0 += kW) Rows<1>(g, r0);
  if (r0 < g.m) TailRows(g, r0);
}

void DotRows(long m, long n, long k, const float* w, const float* x, long ldx, const float* bias,
             float* out, long ldc) {
  const long kv = k - k % kW;  // the part of the inner dimension in whole vectors
  for (long r = 0; r < m; ++r) {
    const float* wr = w + r * k;
    const float b = bias ? bias[r] : 0.0f;
    for (long c = 0; c < n; ++c) {
      const float* xc = x + c * ldx;
      // Two accumulators, then a fixed tree over the lanes.
      VF acc0{}, acc1{};
      long p = 0;
      for (; p + 2 * kW <= kv; p += 2 * kW) {
        acc0 += Load(wr + p) * Load(xc + p);
        acc1 += Load(wr + p + kW) * Load(xc + p + kW);
      }
      if (p < kv) acc0 += Load(wr + p) * Load(xc + p);
      float s = HorizontalSum(acc0 + acc1);
      for (p = kv; p < k; ++p) s += wr[p] * xc[p];
      out[r + c * ldc] = b + s;
    }
  }
}

void RowSums(long m, long n, const float* x, long ldx, float* out) {
  // Columns in order into one accumulator per row; rows in groups of four vectors, so that four
  // independent sums run at once.
  long r0 = 0;
  for (; r0 + 4 * kW <= m; r0 += 4 * kW) {
    VF s0{}, s1{}, s2{}, s3{};
    for (long c = 0; c < n; ++c) {
      const float* xc = x + r0 + c * ldx;
      s0 += Load(xc);
      s1 += Load(xc + kW);
      s2 += Load(xc + 2 * kW);
      s3 += Load(xc + 3 * kW);
    }
    Store(out + r0, s0);
    Store(out + r0 + kW, s1);
    Store(out + r0 + 2 * kW, s2);
    Store(out + r0 + 3 * kW, s3);
  }
  for (; r0 + kW <= m; r0 += kW) {
    VF s{};
    for (long c = 0; c < n; ++c) s += Load(x + r0 + c * ldx);
    Store(out + r0, s);
  }
  for (; r0 < m; ++r0) {
    float s = 0.0f;
    for (long c = 0; c < n; ++c) s += x[r0 + c * ldx];
    out[r0] = s;
  }
}

}  // namespace spotter::agents::common::SPOTTER_GEMM_NS
