#include "gae.h"

#include <cmath>

namespace spotter::agents::common {

Eigen::VectorXf NormalizeAdvantages(const Eigen::VectorXf& advantages) {
  const Eigen::Index n = advantages.size();
  if (n < 2) return advantages;
  const Eigen::VectorXd a = advantages.cast<double>();
  const double mean = a.mean();
  const double std = std::sqrt((a.array() - mean).square().sum() / double(n - 1));
  return ((a.array() - mean) / (std + 1e-8)).cast<float>().matrix();
}

}  // namespace spotter::agents::common
