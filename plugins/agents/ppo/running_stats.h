// Running statistics for observation normalization and reward scaling, as Gymnasium's
// NormalizeObservation and NormalizeReward wrappers compute them. Torch-free.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace spotter::agents::ppo {

/// Running mean and (population) variance of vectors, merged batch by batch with the parallel
/// algorithm of Chan et al. (1979), exactly as Gymnasium's RunningMeanStd: it starts at mean 0,
/// variance 1 and a count of 1e-4.
struct RunningMeanStd {
  Eigen::VectorXd mean;
  Eigen::VectorXd var;
  double count = 1e-4;

  /// Restarts with `size` entries.
  void Reset(Eigen::Index size) {
    mean = Eigen::VectorXd::Zero(size);
    var = Eigen::VectorXd::Ones(size);
    count = 1e-4;
  }

  /// Merges a batch whose columns are samples.
  void Update(const Eigen::Ref<const Eigen::MatrixXd>& batch) {
    const double n = static_cast<double>(batch.cols());
    if (n == 0) return;
    const Eigen::VectorXd batch_mean = batch.rowwise().mean();
    const Eigen::VectorXd batch_var =
        (batch.colwise() - batch_mean).array().square().rowwise().sum().matrix() / n;
    const Eigen::VectorXd delta = batch_mean - mean;
    const double total = count + n;
    mean += delta * (n / total);
    const Eigen::ArrayXd m2 =
        var.array() * count + batch_var.array() * n + delta.array().square() * (count * n / total);
    var = (m2 / total).matrix();
    count = total;
  }
};

/// Gymnasium's normalization of one observation entry: (x - mean) / sqrt(var + 1e-8), clipped to
/// [-clip, clip].
inline double NormalizeEntry(double x, double mean, double var, double clip) {
  return std::clamp((x - mean) / std::sqrt(var + 1e-8), -clip, clip);
}

}  // namespace spotter::agents::ppo
