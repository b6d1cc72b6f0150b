// Small dense products for the MLP passes, on float32 column-major matrices: one kernel that
// keeps a block of C in registers while the inner dimension runs (the batch as matrix columns).
// It is compiled three times, for AVX-512, for AVX2 with FMA and for the x86-64 baseline
// (gemm_avx512.cc, gemm_avx2.cc, gemm_generic.cc), and Gemm() calls the variant the CPU supports,
// chosen once. Torch-free and allocation-free.
//
// Numbers: every entry of C is its own sequential sum over the inner index, in index order,
// started from the bias; the AVX-512 and AVX2 variants contract each step into an FMA, the
// baseline one does not. So the results are the same run after run on one machine, and can
// differ in the last bits between machines with and without FMA.
#pragma once

namespace spotter::agents::common {

/// C(r, c) = [C(r, c) +] act(bias(r) + sum_p A(r, p) B(p, c)) for r < m, c < n, with
/// A(r, p) = a[r + p lda], B(p, c) = b[p b_row + c b_col], C(r, c) = c[r + c ldc]; act is relu or
/// none; with `mask`, entries whose mask[r + c ldm] is not > 0 become 0 (the relu derivative).
struct GemmArgs {
  long m = 0, n = 0, k = 0;
  const float* a = nullptr;
  long lda = 0;
  const float* b = nullptr;
  long b_row = 0, b_col = 0;
  float* c = nullptr;
  long ldc = 0;
  const float* bias = nullptr;
  bool relu = false;
  const float* mask = nullptr;
  long ldm = 0;
  bool accumulate = false;
};

/// The product of GemmArgs, on the variant for this CPU.
void Gemm(const GemmArgs& args);

/// out[r + c ldc] = bias[r] + sum_p w[r k + p] x[p + c ldx] for r < m, c < n: a layer with few
/// outputs (a policy or value head) on torch's row-major weight, as dot products along p.
void DotRows(long m, long n, long k, const float* w, const float* x, long ldx, const float* bias,
             float* out, long ldc);

/// out[r] = sum_c x[r + c ldx] (in column order) for r < m: a bias gradient.
void RowSums(long m, long n, const float* x, long ldx, float* out);

/// The variant in use: "avx512", "avx2" or "generic".
const char* GemmVariant();

// The variants (gemm_impl.inc).
namespace avx512 {
void Gemm(const GemmArgs& args);
void DotRows(long m, long n, long k, const float* w, const float* x, long ldx, const float* bias,
             float* out, long ldc);
void RowSums(long m, long n, const float* x, long ldx, float* out);
}  // namespace avx512
namespace avx2 {
void Gemm(const GemmArgs& args);
void DotRows(long m, long n, long k, const float* w, const float* x, long ldx, const float* bias,
             float* out, long ldc);
void RowSums(long m, long n, const float* x, long ldx, float* out);
}  // namespace avx2
namespace generic {
void Gemm(const GemmArgs& args);
void DotRows(long m, long n, long k, const float* w, const float* x, long ldx, const float* bias,
             float* out, long ldc);
void RowSums(long m, long n, const float* x, long ldx, float* out);
}  // namespace generic

}  // namespace spotter::agents::common
