// torch.optim.Adam and torch.nn.utils.clip_grad_norm_ on one flat float32 buffer, with torch's
// arithmetic (tested against libtorch in ppo_test.cc). Torch-free.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "kernels.h"

namespace spotter::agents::common {

/// Adam (Kingma & Ba 2015) as torch 1.13 implements it, without weight decay or amsgrad:
///
///     m = b1 m + (1 - b1) g;   v = b2 v + (1 - b2) g^2
///     p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
struct Adam {
  Eigen::VectorXf exp_avg;
  Eigen::VectorXf exp_avg_sq;
  std::int64_t step = 0;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-5;  ///< CleanRL's, not torch's default 1e-8.

  /// Zero moments for `size` parameters.
  void Reset(std::int64_t size) {
    exp_avg = Eigen::VectorXf::Zero(size);
    exp_avg_sq = Eigen::VectorXf::Zero(size);
    step = 0;
  }

  /// One step with learning rate `lr`. With `split` >= 0 the parameters [0, split) and
  /// [split, size) are corrected as if one Adam, one age counter, stepped them one after the
  /// other (RLtools' PPO steps its actor, then its critic, with one optimizer): at the t-th call
  /// the first part uses t' = 2t - 1 in the bias corrections, the rest t' = 2t. `step` counts the
  /// calls either way.
  void Step(float* params, const float* grads, double lr, std::int64_t split = -1) {
    ++step;
    if (split < 0) {
      Range(params, grads, 0, exp_avg.size(), lr, step);
      return;
    }
    Range(params, grads, 0, split, lr, 2 * step - 1);
    Range(params, grads, split, exp_avg.size() - split, lr, 2 * step);
  }

 private:
  void Range(float* params, const float* grads, std::int64_t first, std::int64_t n, double lr,
             std::int64_t age) {
    const double bias_correction1 = 1.0 - std::pow(beta1, double(age));
    const double bias_correction2 = 1.0 - std::pow(beta2, double(age));
    AdamUpdate(params + first, exp_avg.data() + first, exp_avg_sq.data() + first, grads + first, n,
               float(beta1), float(beta2), float(lr / bias_correction1),
               float(std::sqrt(bias_correction2)), float(eps));
  }
};

/// clip_grad_norm_: scales the gradient by min(1, max_norm / (norm + 1e-6)) where norm is its
/// Euclidean norm; max_norm <= 0 leaves it alone. Returns the norm before clipping.
inline double ClipGradNorm(float* grads, std::int64_t size, double max_norm) {
  Eigen::Map<Eigen::VectorXf> g(grads, size);
  const double norm = std::sqrt(g.cast<double>().squaredNorm());
  if (max_norm > 0) {
    const double coef = max_norm / (norm + 1e-6);
    if (coef < 1.0) g *= float(coef);
  }
  return norm;
}

}  // namespace spotter::agents::common
