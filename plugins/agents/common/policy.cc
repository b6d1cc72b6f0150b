#include "policy.h"

#include <algorithm>
#include <cmath>

#include "spotter/error.h"

namespace spotter::agents::common {

SpaceSizes ReadSpaces(const std::string& who, const AgentSetup& setup) {
  const auto* obs_box = std::get_if<Box>(&setup.observation_space);
  if (obs_box == nullptr) {
    throw CompatibilityError(who + ": observation space " + Describe(setup.observation_space) +
                             " is not supported; use a Box");
  }
  SpaceSizes out;
  out.observation = static_cast<int>(obs_box->size());
  if (const auto* d = std::get_if<Discrete>(&setup.action_space)) {
    out.space.discrete_start = d->start;
    out.outputs = static_cast<int>(d->n);
  } else {
    const auto& box = std::get<Box>(setup.action_space);
    out.space.discrete = false;
    out.space.low = box.low;
    out.space.high = box.high;
    out.outputs = static_cast<int>(box.size());
  }
  if (out.observation == 0 || out.outputs == 0) {
    throw CompatibilityError(who + ": empty observation or action space (" +
                             Describe(setup.observation_space) + ", " +
                             Describe(setup.action_space) + ")");
  }
  return out;
}
namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;  // 0.5 * log(2 pi)

}  // namespace

double ChooseAction(const Eigen::Ref<const Eigen::VectorXf>& out, const float* log_std,
                    const PolicySpace& space, bool deterministic, Rng& rng,
                    Eigen::Ref<Eigen::VectorXf> stored, Eigen::Ref<Eigen::VectorXd> action) {
  if (space.discrete) {
    // Categorical(logits): the argmax, or an inverse-CDF draw from softmax(logits).
    Eigen::Index k = 0;
    const double max = double(out.maxCoeff(&k));
    double log_prob = 0.0;
    if (!deterministic) {
      double sum = 0.0;
      for (Eigen::Index i = 0; i < out.size(); ++i) sum += std::exp(double(out[i]) - max);
      const double u = rng.Uniform01() * sum;
      double cumulative = 0.0;
      k = out.size() - 1;
      for (Eigen::Index i = 0; i < out.size() - 1; ++i) {
        cumulative += std::exp(double(out[i]) - max);
        if (u < cumulative) {
          k = i;
          break;
        }
      }
      log_prob = double(out[k]) - max - std::log(sum);
    }
    stored[0] = static_cast<float>(k);
    action[0] = static_cast<double>(space.discrete_start + k);
    return log_prob;
  }
  // Normal(mu, exp(log_std)): the mean, or mu + sigma * N(0, 1). The log-probability is of the
  // unclipped sample; the action returned is clipped to the Box.
  double log_prob = 0.0;
  for (Eigen::Index d = 0; d < out.size(); ++d) {
    float a = out[d];
    if (!deterministic) {
      const double sigma = std::exp(double(log_std[d]));
      a = static_cast<float>(double(out[d]) + sigma * rng.Normal());
      const double z = (double(a) - double(out[d])) / sigma;
      log_prob += -0.5 * z * z - double(log_std[d]) - kHalfLog2Pi;
    }
    stored[d] = a;
    action[d] = std::clamp(double(a), space.low[d], space.high[d]);
  }
  return log_prob;
}

}  // namespace spotter::agents::common
