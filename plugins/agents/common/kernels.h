// Element-wise kernels of the MLP passes on raw float columns, compiled for several instruction
// sets and picked at load time for the CPU (GCC target_clones), so the plugin stays portable and
// still uses AVX2/AVX-512 where it has them. Every clone does the same IEEE operations in the same
// order (kernels.cc is built with -ffp-contract=off), so results do not depend on the CPU.
#pragma once

#include <cstdint>

namespace spotter::agents::common {

/// z[i, j] = tanh(z[i, j] + b[i]) over a column-major (rows x cols) matrix. tanh is Eigen's
/// rational approximation (generic_fast_tanh_float, a few float ulp).
void BiasTanh(float* z, const float* b, std::int64_t rows, std::int64_t cols);

/// z[i, j] = max(z[i, j] + b[i], 0).
void BiasRelu(float* z, const float* b, std::int64_t rows, std::int64_t cols);

/// d[k] *= 1 - h[k]^2, the tanh derivative from its output.
void TanhBackward(float* d, const float* h, std::int64_t n);

/// d[k] = h[k] > 0 ? d[k] : 0, the relu derivative from its output.
void ReluBackward(float* d, const float* h, std::int64_t n);

/// One Adam step over `n` parameters p with moments m and v (adam.h gives the formula):
/// m = b1 m + (1 - b1) g;  v = b2 v + (1 - b2) g^2;  p -= step_size m / (sqrt(v) / sqrt_bc2 + eps).
void AdamUpdate(float* p, float* m, float* v, const float* g, std::int64_t n, float b1, float b2,
                float step_size, float sqrt_bc2, float eps);

}  // namespace spotter::agents::common
