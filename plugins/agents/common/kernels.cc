#include "kernels.h"

#include <cmath>

// Clones for x86-64-v4 (AVX-512), v3 (AVX2) and the baseline; other targets get one version.
// The cloned functions have internal linkage, so their resolvers are not exported.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SPOTTER_KERNEL_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SPOTTER_KERNEL_CLONES
#endif

namespace spotter::agents::common {
namespace {

/// Eigen 3.4's generic_fast_tanh_float as scalar code the compiler vectorizes.
inline float FastTanh(float a) {
  const float clamp = 7.90531110763549805f;
  const float x = a > clamp ? clamp : (a < -clamp ? -clamp : a);
  const float x2 = x * x;
  float p = -2.76076847742355e-16f;
  p = p * x2 + 2.00018790482477e-13f;
  p = p * x2 + -8.60467152213735e-11f;
  p = p * x2 + 5.12229709037114e-08f;
  p = p * x2 + 1.48572235717979e-05f;
  p = p * x2 + 6.37261928875436e-04f;
  p = p * x2 + 4.89352455891786e-03f;
  p = p * x;
  float q = 1.19825839466702e-06f;
  q = q * x2 + 1.18534705686654e-04f;
  q = q * x2 + 2.26843463243900e-03f;
  q = q * x2 + 4.89352518554385e-03f;
  return std::fabs(a) < 0.0004f ? a : p / q;
}

SPOTTER_KERNEL_CLONES
void BiasTanhImpl(float* __restrict z, const float* __restrict b, std::int64_t rows,
                  std::int64_t cols) {
  for (std::int64_t j = 0; j < cols; ++j) {
    float* __restrict c = z + j * rows;
    for (std::int64_t i = 0; i < rows; ++i) c[i] = FastTanh(c[i] + b[i]);
  }
}

SPOTTER_KERNEL_CLONES
void BiasReluImpl(float* __restrict z, const float* __restrict b, std::int64_t rows,
                  std::int64_t cols) {
  for (std::int64_t j = 0; j < cols; ++j) {
    float* __restrict c = z + j * rows;
    for (std::int64_t i = 0; i < rows; ++i) {
      const float v = c[i] + b[i];
      c[i] = v > 0.0f ? v : 0.0f;
    }
  }
}

SPOTTER_KERNEL_CLONES
void TanhBackwardImpl(float* __restrict d, const float* __restrict h, std::int64_t n) {
  for (std::int64_t k = 0; k < n; ++k) d[k] *= 1.0f - h[k] * h[k];
}

SPOTTER_KERNEL_CLONES
void ReluBackwardImpl(float* __restrict d, const float* __restrict h, std::int64_t n) {
  for (std::int64_t k = 0; k < n; ++k) d[k] = h[k] > 0.0f ? d[k] : 0.0f;
}

SPOTTER_KERNEL_CLONES
void AdamUpdateImpl(float* __restrict p, float* __restrict m, float* __restrict v,
                    const float* __restrict g, std::int64_t n, float b1, float b2, float step_size,
                    float sqrt_bc2, float eps) {
  const float c1 = 1.0f - b1, c2 = 1.0f - b2;
  for (std::int64_t k = 0; k < n; ++k) {
    m[k] = m[k] * b1 + c1 * g[k];
    v[k] = v[k] * b2 + c2 * g[k] * g[k];
    p[k] -= step_size * m[k] / (std::sqrt(v[k]) / sqrt_bc2 + eps);
  }
}

}  // namespace

void BiasTanh(float* z, const float* b, std::int64_t rows, std::int64_t cols) {
  BiasTanhImpl(z, b, rows, cols);
}
void BiasRelu(float* z, const float* b, std::int64_t rows, std::int64_t cols) {
  BiasReluImpl(z, b, rows, cols);
}
void TanhBackward(float* d, const float* h, std::int64_t n) { TanhBackwardImpl(d, h, n); }
void ReluBackward(float* d, const float* h, std::int64_t n) { ReluBackwardImpl(d, h, n); }
void AdamUpdate(float* p, float* m, float* v, const float* g, std::int64_t n, float b1, float b2,
                float step_size, float sqrt_bc2, float eps) {
  AdamUpdateImpl(p, m, v, g, n, b1, b2, step_size, sqrt_bc2, eps);
}

}  // namespace spotter::agents::common
