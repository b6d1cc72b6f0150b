// torch.optim.RMSprop (no momentum, not centered, no weight decay) on one flat float32 buffer,
// the optimizer Stable-Baselines3's A2C uses by default (alpha 0.99, eps 1e-5). Torch-free.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace spotter::agents::common {

/// RMSprop (Tieleman & Hinton 2012) as torch implements it, eps outside the square root:
///
///     v = alpha v + (1 - alpha) g^2;   p -= lr g / (sqrt(v) + eps)
struct RmsProp {
  Eigen::VectorXf square_avg;
  std::int64_t step = 0;  ///< Steps taken (kept for the record; the rule does not use it).
  double alpha = 0.99;
  double eps = 1e-5;

  /// Zero averages for `size` parameters.
  void Reset(std::int64_t size) {
    square_avg = Eigen::VectorXf::Zero(size);
    step = 0;
  }

  /// One step with learning rate `lr`, in float32 as torch's.
  void Step(float* params, const float* grads, double lr) {
    ++step;
    const float a = float(alpha), one_minus_a = float(1.0 - alpha), e = float(eps);
    const float neg_lr = float(-lr);
    for (Eigen::Index i = 0; i < square_avg.size(); ++i) {
      const float g = grads[i];
      const float v = square_avg[i] * a + one_minus_a * (g * g);
      square_avg[i] = v;
      params[i] += neg_lr * (g / (std::sqrt(v) + e));
    }
  }
};

}  // namespace spotter::agents::common
