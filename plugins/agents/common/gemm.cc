#include "gemm.h"

namespace spotter::agents::common {
namespace {

struct Variant {
  void (*gemm)(const GemmArgs&);
  void (*dot_rows)(long, long, long, const float*, const float*, long, const float*, float*, long);
  void (*row_sums)(long, long, const float*, long, float*);
  const char* name;
};

Variant Choose() {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")) {
    return {avx512::Gemm, avx512::DotRows, avx512::RowSums, "avx512"};
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    return {avx2::Gemm, avx2::DotRows, avx2::RowSums, "avx2"};
  }
#endif
  return {generic::Gemm, generic::DotRows, generic::RowSums, "generic"};
}

const Variant& Chosen() {
  static const Variant variant = Choose();
  return variant;
}

}  // namespace

void Gemm(const GemmArgs& args) { Chosen().gemm(args); }
void DotRows(long m, long n, long k, const float* w, const float* x, long ldx, const float* bias,
             float* out, long ldc) {
  Chosen().dot_rows(m, n, k, w, x, ldx, bias, out, ldc);
}
void RowSums(long m, long n, const float* x, long ldx, float* out) {
  Chosen().row_sums(m, n, x, ldx, out);
}
const char* GemmVariant() { return Chosen().name; }

}  // namespace spotter::agents::common
