#include "trpo.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numeric>

#include "gae.h"
#include "spotter/error.h"
#include "spotter/io.h"
#include "spotter/plugin.h"
#include "state_file.h"

namespace spotter::agents {
namespace {

constexpr const char* kWho = "agent 'trpo'";
constexpr const char* kStateFile = "trpo_state.bin";
constexpr common::StateFormat kStateFormat{kWho, "TRPO state", "spotter-trpo-state\n", 1};
constexpr double kHalfLog2Pi = 0.91893853320467274178;  // 0.5 * log(2 pi)
constexpr int kMaxWidth = 4096;
constexpr std::int64_t kMaxBatch = std::int64_t{1} << 24;  // samples per rollout

std::vector<int> HiddenSizes(const std::string& text) {
  std::vector<int> sizes;
  if (!common::ParseHiddenSizes(text, kMaxWidth, sizes)) {
    throw ParamError(std::string(kWho) +
                     ": 'hidden_sizes' must be a comma-separated list of layer widths in [1, " +
                     std::to_string(kMaxWidth) + "] such as \"64,64\" (got \"" + text + "\")");
  }
  return sizes;
}

/// log softmax of a column of logits, in double.
Eigen::VectorXd LogSoftmax(const Eigen::Ref<const Eigen::VectorXf>& logits) {
  const Eigen::VectorXd z = logits.cast<double>();
  const double max = z.maxCoeff();
  return z.array() - (max + std::log((z.array() - max).exp().sum()));
}

}  // namespace

namespace trpo {

Eigen::VectorXd ConjugateGradient(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& a,
                                  const Eigen::VectorXd& b, int max_iter, double residual_tol) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  Eigen::VectorXd r = b;  // b - A 0
  double rr = r.squaredNorm();
  if (rr < residual_tol) return x;
  Eigen::VectorXd p = r;
  for (int i = 0; i < max_iter; ++i) {
    const Eigen::VectorXd ap = a(p);
    const double alpha = rr / p.dot(ap);
    x += alpha * p;
    if (i == max_iter - 1) break;
    r -= alpha * ap;
    const double rr_new = r.squaredNorm();
    if (rr_new < residual_tol) break;
    p = r + (rr_new / rr) * p;
    rr = rr_new;
  }
  return x;
}

PolicyStep::PolicyStep(const common::NetLayout& layout, const PolicyBatch& batch)
    : layout_(layout), batch_(batch), actor_size_(layout.critic.layers.front().weight) {}

void PolicyStep::Reset(const float* params) {
  old_params_.assign(params, params + actor_size_);
  const Eigen::Index m = batch_.obs.cols();
  const double inv_m = 1.0 / double(m);
  common::MlpForward(layout_.actor, old_params_.data(), batch_.obs, trace_);
  const Eigen::MatrixXf& out = trace_.output;
  const Eigen::Index a_dim = out.rows();
  old_out_ = out.cast<double>();
  old_logp_.resize(m);
  d_out_.resize(a_dim, m);
  Eigen::VectorXd d_log_std;
  if (layout_.discrete) {
    old_p_.resize(a_dim, m);
    old_logsm_.resize(a_dim, m);
  } else {
    old_log_std_ =
        Eigen::Map<const Eigen::VectorXf>(params + layout_.log_std, a_dim).cast<double>();
    d_log_std = Eigen::VectorXd::Zero(a_dim);
  }
  // g = mean(A grad log pi(a|s)) at the old policy (the ratio is 1 there).
  for (Eigen::Index j = 0; j < m; ++j) {
    const double c = double(batch_.advantages[j]) * inv_m;
    if (layout_.discrete) {
      // d log pi_a / d z_k = [k = a] - p_k.
      old_logsm_.col(j) = LogSoftmax(out.col(j));
      old_p_.col(j) = old_logsm_.col(j).array().exp();
      const auto action = static_cast<Eigen::Index>(batch_.actions(0, j));
      old_logp_[j] = old_logsm_(action, j);
      for (Eigen::Index k = 0; k < a_dim; ++k)
        d_out_(k, j) = static_cast<float>(c * ((k == action ? 1.0 : 0.0) - old_p_(k, j)));
    } else {
      // d log pi / d mu_d = z_d / sigma_d; d log pi / d log sigma_d = z_d^2 - 1.
      double logp = 0.0;
      for (Eigen::Index d = 0; d < a_dim; ++d) {
        const double sigma = std::exp(old_log_std_[d]);
        const double z = (double(batch_.actions(d, j)) - old_out_(d, j)) / sigma;
        logp += -0.5 * z * z - old_log_std_[d] - kHalfLog2Pi;
        d_out_(d, j) = static_cast<float>(c * z / sigma);
        d_log_std[d] += c * (z * z - 1.0);
      }
      old_logp_[j] = logp;
    }
  }
  back_.assign(std::size_t(actor_size_), 0.0f);
  common::MlpBackward(layout_.actor, old_params_.data(), batch_.obs, trace_, d_out_, back_.data(),
                      scratch_);
  gradient_ = Eigen::Map<const Eigen::VectorXf>(back_.data(), actor_size_).cast<double>();
  if (!layout_.discrete) gradient_.segment(layout_.log_std, a_dim) = d_log_std;
}

Eigen::VectorXd PolicyStep::FisherVector(const Eigen::VectorXd& v, double damping) {
  const Eigen::Index m = batch_.obs.cols();
  const double inv_m = 1.0 / double(m);
  tangent_.resize(std::size_t(actor_size_));
  Eigen::Map<Eigen::VectorXf>(tangent_.data(), actor_size_) = v.cast<float>();
  // J v: how the logits or means move along v.
  common::MlpJvp(layout_.actor, old_params_.data(), tangent_.data(), batch_.obs, trace_, d_out_,
                 jvp_scratch_);
  // M J v / m, M the Hessian of KL(q || p_old) in the distribution's parameters at q = p_old:
  // diag(p) - p p^T for logits, 1 / sigma^2 for a Gaussian mean (and 2 for its log-std, below;
  // the mean-log-std block is 0).
  const Eigen::Index a_dim = d_out_.rows();
  for (Eigen::Index j = 0; j < m; ++j) {
    if (layout_.discrete) {
      const Eigen::VectorXd dz = d_out_.col(j).cast<double>();
      const double pdz = old_p_.col(j).dot(dz);
      for (Eigen::Index k = 0; k < a_dim; ++k)
        d_out_(k, j) = static_cast<float>(old_p_(k, j) * (dz[k] - pdz) * inv_m);
    } else {
      for (Eigen::Index d = 0; d < a_dim; ++d)
        d_out_(d, j) =
            static_cast<float>(double(d_out_(d, j)) * std::exp(-2.0 * old_log_std_[d]) * inv_m);
    }
  }
  // J^T (M J v).
  common::MlpBackward(layout_.actor, old_params_.data(), batch_.obs, trace_, d_out_, back_.data(),
                      scratch_);
  Eigen::VectorXd fv = Eigen::Map<const Eigen::VectorXf>(back_.data(), actor_size_).cast<double>();
  if (!layout_.discrete)
    fv.segment(layout_.log_std, a_dim) = 2.0 * v.segment(layout_.log_std, a_dim);
  return fv + damping * v;
}

void PolicyStep::Evaluate(const float* params, double& objective, double& kl) {
  const Eigen::Index m = batch_.obs.cols();
  common::MlpForward(layout_.actor, params, batch_.obs, eval_trace_);
  const Eigen::MatrixXf& out = eval_trace_.output;
  const Eigen::Index a_dim = out.rows();
  Eigen::VectorXd log_std;
  if (!layout_.discrete)
    log_std = Eigen::Map<const Eigen::VectorXf>(params + layout_.log_std, a_dim).cast<double>();
  double sum_objective = 0.0, sum_kl = 0.0;
  for (Eigen::Index j = 0; j < m; ++j) {
    double logp = 0.0;
    if (layout_.discrete) {
      // KL(new || old) = sum_k p_k (log p_k - log p_old_k).
      const Eigen::VectorXd lp = LogSoftmax(out.col(j));
      logp = lp[static_cast<Eigen::Index>(batch_.actions(0, j))];
      sum_kl += (lp.array().exp() * (lp - old_logsm_.col(j)).array()).sum();
    } else {
      // Per entry: log(s_old / s) + (s^2 + (mu - mu_old)^2) / (2 s_old^2) - 1/2.
      for (Eigen::Index d = 0; d < a_dim; ++d) {
        const double mu = double(out(d, j)), sigma = std::exp(log_std[d]);
        const double z = (double(batch_.actions(d, j)) - mu) / sigma;
        logp += -0.5 * z * z - log_std[d] - kHalfLog2Pi;
        const double var_old = std::exp(2.0 * old_log_std_[d]);
        const double dmu = mu - old_out_(d, j);
        sum_kl +=
            old_log_std_[d] - log_std[d] + (sigma * sigma + dmu * dmu) / (2.0 * var_old) - 0.5;
      }
    }
    sum_objective += double(batch_.advantages[j]) * std::exp(logp - old_logp_[j]);
  }
  objective = sum_objective / double(m);
  kl = sum_kl / double(m);
}

StepResult PolicyStep::Run(float* params, const StepConfig& config) {
  Reset(params);
  StepResult result;
  result.objective_before = batch_.advantages.cast<double>().mean();
  result.objective = result.objective_before;
  // s = (F + damping)^-1 g, and the step that makes the quadratic model's KL target_kl.
  const auto fisher = [&](const Eigen::VectorXd& v) { return FisherVector(v, config.cg_damping); };
  const Eigen::VectorXd s = ConjugateGradient(fisher, gradient_, config.cg_max_steps);
  const double shs = s.dot(fisher(s));
  if (!(shs > 0) || !std::isfinite(shs)) return result;  // no direction (g = 0)
  result.step_size = std::sqrt(2.0 * config.target_kl / shs);
  // Backtracking: theta_old + step_size c^k s for k = 0, 1, ..., the first that improves the
  // surrogate within the trust region is kept.
  std::vector<float> candidate(old_params_);
  double coeff = 1.0;
  for (int k = 0; k < config.line_search_max_iter; ++k) {
    const double scale = coeff * result.step_size;
    for (std::int64_t i = 0; i < actor_size_; ++i)
      candidate[i] = static_cast<float>(double(old_params_[i]) + scale * s[i]);
    // The critic's parameters are not read: only the actor's part of `params` moves.
    double objective = 0.0, kl = 0.0;
    Evaluate(candidate.data(), objective, kl);
    ++result.tries;
    if (k == 0) result.full_step_kl = kl;
    if (kl <= config.target_kl && objective > result.objective_before) {
      std::copy(candidate.begin(), candidate.end(), params);
      result.accepted = true;
      result.objective = objective;
      result.kl = kl;
      return result;
    }
    coeff *= config.line_search_shrinking_factor;
  }
  std::copy(old_params_.begin(), old_params_.end(), params);  // unchanged
  return result;
}

}  // namespace trpo

ParamSchema Trpo::Schema() {
  return ParamSchema()
      .Int("num_envs", 1, "", "env instances stepped side by side (SB3's n_envs)")
      .Range(1, 4096)
      .Int("n_steps", 2048, "", "steps of each env instance per rollout (one update each)")
      .Range(1, 1000000)
      .Int("batch_size", 128, "", "minibatch size of the critic's Adam steps")
      .Range(1, 16777216)
      .Double("learning_rate", 1e-3, "", "the critic's Adam learning rate")
      .Range(0, 1)
      .Double("gamma", 0.99, "", "discount factor")
      .Range(0, 1)
      .Double("gae_lambda", 0.95, "", "GAE lambda")
      .Range(0, 1)
      .Int("cg_max_steps", 15, "", "conjugate-gradient iterations for the search direction")
      .Range(1, 1000)
      .Double("cg_damping", 0.1, "", "damping added to the Fisher matrix: (F + damping I) s = g")
      .Range(0, 1e6)
      .Double("line_search_shrinking_factor", 0.8, "",
              "backtracking: each rejected step is shrunk by this factor")
      .Range(0.01, 0.99)
      .Int("line_search_max_iter", 10, "", "steps the line search tries before giving up")
      .Range(1, 1000)
      .Int("n_critic_updates", 10, "", "epochs of critic minibatches per rollout")
      .Range(1, 1000)
      .Double("target_kl", 0.01, "",
              "trust region: the largest mean KL(new || old) a kept step may have (max_kl)")
      .Range(1e-8, 10)
      .Bool("normalize_advantage", true, "normalize the rollout's advantages (mean 0, std 1)")
      .Int("sub_sampling_factor", 1, "",
           "the policy step uses every k-th sample of a shuffled rollout (1: all)")
      .Range(1, 1000)
      .Double("adam_eps", 1e-5, "", "the critic's Adam epsilon (SB3's 1e-5)")
      .Range(0, 1)
      .Bool("norm_obs", false, "normalize observations by running mean and variance")
      .Bool("norm_reward", false, "scale rewards by the running std of the discounted return")
      .Double("clip_obs", 10.0, "", "clip of normalized observations (VecNormalize's clip_obs)")
      .Range(0, 1e6)
      .Double("clip_reward", 10.0, "", "clip of scaled rewards (VecNormalize's clip_reward)")
      .Range(0, 1e6)
      .String("hidden_sizes", "64,64",
              "widths of the hidden layers of actor and critic, e.g. 64,64")
      .Choice("activation", "tanh", {"tanh", "relu"}, "activation of the hidden layers")
      .Double("init_log_std", 0.0, "", "initial log std of Gaussian actions (SB3's log_std_init)")
      .Range(-20, 5)
      .Choice("init", "orthogonal", {"orthogonal", "uniform"},
              "weights: orthogonal (SB3's ortho_init: gains sqrt 2, 0.01 policy, 1 value) or "
              "torch.nn.Linear's U(+-1/sqrt(fan_in)) (ortho_init=False)");
}

Trpo::Trpo(const ParamValues& values)
    : num_envs_(static_cast<int>(values.GetInt("num_envs"))),
      n_steps_(static_cast<int>(values.GetInt("n_steps"))),
      batch_size_(static_cast<int>(values.GetInt("batch_size"))),
      learning_rate_(values.GetDouble("learning_rate")),
      gamma_(values.GetDouble("gamma")),
      gae_lambda_(values.GetDouble("gae_lambda")),
      step_{static_cast<int>(values.GetInt("cg_max_steps")), values.GetDouble("cg_damping"),
            values.GetDouble("line_search_shrinking_factor"),
            static_cast<int>(values.GetInt("line_search_max_iter")), values.GetDouble("target_kl")},
      n_critic_updates_(static_cast<int>(values.GetInt("n_critic_updates"))),
      normalize_advantage_(values.GetBool("normalize_advantage")),
      sub_sampling_factor_(static_cast<int>(values.GetInt("sub_sampling_factor"))),
      adam_eps_(values.GetDouble("adam_eps")),
      norm_obs_(values.GetBool("norm_obs")),
      norm_reward_(values.GetBool("norm_reward")),
      clip_obs_(values.GetDouble("clip_obs")),
      clip_reward_(values.GetDouble("clip_reward")),
      hidden_(HiddenSizes(values.GetString("hidden_sizes"))),
      activation_(values.GetString("activation") == "relu" ? common::Activation::kRelu
                                                           : common::Activation::kTanh),
      init_log_std_(values.GetDouble("init_log_std")),
      init_(values.GetString("init") == "uniform" ? common::Init::kUniform
                                                  : common::Init::kOrthogonal) {
  if (std::int64_t{n_steps_} * num_envs_ > kMaxBatch) {
    throw ParamError(std::string(kWho) + ": 'n_steps * num_envs' must be at most " +
                     std::to_string(kMaxBatch) + " (got " + std::to_string(n_steps_) + " * " +
                     std::to_string(num_envs_) + ")");
  }
}

void Trpo::RequireInitialized(const char* call) const {
  if (!initialized_) throw ContractError(std::string(kWho) + ": " + call + " before Initialize()");
}

void Trpo::Initialize(const AgentSetup& setup) {
  const common::SpaceSizes sizes = common::ReadSpaces(kWho, setup);
  space_ = sizes.space;
  obs_size_ = sizes.observation;
  const int outputs = sizes.outputs;
  common::SingleThreadBlas();
  rng_.Seed(setup.seed);
  layout_ = common::MakeNetLayout(obs_size_, outputs, space_.discrete, hidden_, activation_);
  critic_offset_ = layout_.critic.layers.front().weight;
  params_ = Eigen::VectorXf::Zero(layout_.size);
  grads_ = Eigen::VectorXf::Zero(layout_.size);
  common::InitializeNet(layout_, init_log_std_, rng_, params_.data(), init_);
  critic_adam_.Reset(layout_.size - critic_offset_);
  critic_adam_.eps = adam_eps_;
  update_ = 0;
  obs_rms_.Reset(obs_size_);
  reward_scaler_.enabled = norm_reward_;
  reward_scaler_.gamma = gamma_;
  reward_scaler_.clip = clip_reward_;
  reward_scaler_.Reset(num_envs_);
  rollout_.Reset(obs_size_, space_.discrete ? 1 : outputs, n_steps_, num_envs_);
  acting_.layout = &layout_;
  acting_.space = &space_;
  acting_.norm_obs = norm_obs_;
  acting_.clip_obs = clip_obs_;
  acting_.obs_rms = &obs_rms_;
  acting_.rollout = &rollout_;
  acting_.packed_valid = false;
  initialized_ = true;
}

void Trpo::Act(const Eigen::MatrixXd& observations, bool deterministic, Eigen::MatrixXd& actions) {
  RequireInitialized("Act()");
  if (observations.rows() != obs_size_) {
    throw ContractError(std::string(kWho) + ": Act() got observations of " +
                        std::to_string(observations.rows()) + " entries; the space has " +
                        std::to_string(obs_size_));
  }
  acting_.Act(kWho, params_.data(), num_envs_, rng_, observations, deterministic, actions);
}

bool Trpo::Observe(const TransitionBatch& batch) {
  RequireInitialized("Observe()");
  return rollout_.Observe(kWho, batch, reward_scaler_,
                          [this](const auto& column, auto out) { acting_.Normalize(column, out); });
}

double Trpo::FitCritic(const Eigen::VectorXf& returns) {
  // sb3-contrib: n_critic_updates passes of rollout_buffer.get(batch_size), each a fresh
  // permutation (Fisher-Yates from the agent's generator) cut into minibatches, the last one
  // shorter when batch_size does not divide the rollout; one Adam step on
  // F.mse_loss(R, V) = mean((V - R)^2) per minibatch, the actor untouched.
  const int n = static_cast<int>(rollout_.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  double loss_sum = 0.0;
  int minibatches = 0;
  for (int epoch = 0; epoch < n_critic_updates_; ++epoch) {
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng_.UniformInt(i + 1)]);
    for (int start = 0; start < n; start += batch_size_) {
      const int mb = std::min(batch_size_, n - start);
      x_.resize(obs_size_, mb);
      for (int j = 0; j < mb; ++j) x_.col(j) = rollout_.obs.col(order[start + j]);
      common::MlpForward(layout_.critic, params_.data(), x_, value_trace_);
      d_critic_.resize(1, mb);
      double loss = 0.0;
      for (int j = 0; j < mb; ++j) {
        const double diff = double(value_trace_.output(0, j)) - double(returns[order[start + j]]);
        loss += diff * diff / mb;
        d_critic_(0, j) = static_cast<float>(2.0 * diff / mb);
      }
      common::MlpBackward(layout_.critic, params_.data(), x_, value_trace_, d_critic_,
                          grads_.data(), scratch_);
      critic_adam_.Step(params_.data() + critic_offset_, grads_.data() + critic_offset_,
                        learning_rate_);
      loss_sum += loss;
      ++minibatches;
    }
  }
  return loss_sum / std::max(1, minibatches);
}

std::vector<Metric> Trpo::Update() {
  RequireInitialized("Update()");
  if (!rollout_.full()) return {};
  const int n = static_cast<int>(rollout_.size());
  common::Rollout& r = rollout_;
  // V(s_t) and V(s'_t) (rollout.h), then GAE with time-limit bootstrapping (gae.h).
  r.Values(layout_.critic, params_.data(), value_trace_, x_, values_, next_values_);
  Eigen::VectorXf advantages(n), returns(n);
  common::ComputeGae(n_steps_, num_envs_, gamma_, gae_lambda_, r.rewards.data(), values_.data(),
                     next_values_.data(), r.terminated.data(), r.truncated.data(),
                     advantages.data(), returns.data());

  // The policy step's samples: the whole rollout, or every sub_sampling_factor-th sample of a
  // shuffled one (sb3-contrib's sub-sampling); advantages normalized over them.
  trpo::PolicyBatch& pb = policy_batch_;
  std::vector<int> picked(n);
  std::iota(picked.begin(), picked.end(), 0);
  if (sub_sampling_factor_ > 1) {
    for (int i = n - 1; i > 0; --i) std::swap(picked[i], picked[rng_.UniformInt(i + 1)]);
    std::vector<int> every;
    for (int i = 0; i < n; i += sub_sampling_factor_) every.push_back(picked[i]);
    picked = std::move(every);
  }
  const auto m = static_cast<Eigen::Index>(picked.size());
  pb.obs.resize(obs_size_, m);
  pb.actions.resize(r.actions.rows(), m);
  pb.advantages.resize(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    pb.obs.col(j) = r.obs.col(picked[j]);
    pb.actions.col(j) = r.actions.col(picked[j]);
    pb.advantages[j] = advantages[picked[j]];
  }
  if (normalize_advantage_) pb.advantages = common::NormalizeAdvantages(pb.advantages);

  // The natural-gradient step of the actor under the KL constraint (trpo::PolicyStep).
  trpo::PolicyStep step(layout_, pb);
  const trpo::StepResult result = step.Run(params_.data(), step_);
  acting_.packed_valid = false;
  // The critic, after the actor (as sb3-contrib), on the returns of the rollout's values.
  const double value_loss = FitCritic(returns);
  ++update_;
  r.step = 0;
  std::vector<Metric> metrics = {
      {"losses/policy_objective", result.objective},
      {"losses/value_loss", value_loss},
      {"losses/kl_divergence", result.kl},
      {"losses/full_step_kl", result.full_step_kl},
      {"losses/step_size", result.step_size},
      {"losses/line_search_tries", double(result.tries)},
      {"losses/line_search_success", result.accepted ? 1.0 : 0.0},
      {"losses/explained_variance", common::ExplainedVariance(returns, values_)}};
  if (!space_.discrete) {
    const auto log_std = params_.segment(layout_.log_std, layout_.actor.outputs());
    metrics.push_back({"losses/std", log_std.cast<double>().array().exp().mean()});
  }
  return metrics;
}

void Trpo::Save(const std::filesystem::path& dir) const {
  RequireInitialized("Save()");
  common::Writer w;
  // What must match on Load().
  w.Put(obs_size_);
  w.Put(static_cast<std::int32_t>(space_.discrete));
  w.Put(layout_.actor.outputs());
  w.Put(num_envs_);
  w.Put(n_steps_);
  w.PutArray(hidden_.data(), hidden_.size());
  w.Put(static_cast<std::int32_t>(activation_));
  w.Put(static_cast<std::int64_t>(layout_.size));
  // Weights, the critic's Adam, statistics, generator, counters, the rollout as it stands.
  w.PutMatrix(params_);
  w.Put(critic_adam_.step);
  w.PutMatrix(critic_adam_.exp_avg);
  w.PutMatrix(critic_adam_.exp_avg_sq);
  common::PutStats(w, obs_rms_);
  common::PutStats(w, reward_scaler_.rms);
  w.PutMatrix(reward_scaler_.discounted);
  common::PutRng(w, rng_);
  w.Put(update_);
  rollout_.Write(w);
  WriteFileAtomic(dir / kStateFile, common::FrameState(w.out, kStateFormat));
}

void Trpo::CheckShape(common::Reader& rd) const {
  const auto obs_size = rd.Get<int>();
  const auto discrete = rd.Get<std::int32_t>();
  const auto outputs = rd.Get<int>();
  const auto num_envs = rd.Get<int>();
  const auto n_steps = rd.Get<int>();
  const auto layers = rd.Peek<std::uint64_t>();
  if (layers > 1000) rd.Fail("its hidden layer count is out of range");
  std::vector<int> hidden(static_cast<std::size_t>(layers));
  rd.GetArray(hidden.data(), hidden.size());
  const auto activation = rd.Get<std::int32_t>();
  const auto size = rd.Get<std::int64_t>();
  if (obs_size != obs_size_ || bool(discrete) != space_.discrete ||
      outputs != layout_.actor.outputs() || num_envs != num_envs_ || n_steps != n_steps_ ||
      hidden != hidden_ || activation != static_cast<std::int32_t>(activation_) ||
      size != layout_.size) {
    rd.Fail("it was saved by an agent of another shape (" + std::to_string(obs_size) +
            " observation entries, " + std::to_string(outputs) +
            (discrete ? " actions" : " action entries") + ", num_envs " + std::to_string(num_envs) +
            ", n_steps " + std::to_string(n_steps) + ", or other hidden_sizes or activation)");
  }
}

void Trpo::Load(const std::filesystem::path& dir) {
  RequireInitialized("Load()");
  const std::string path = (dir / kStateFile).string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(std::string(kWho) + ": cannot read '" + path + "'");
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string payload = common::UnframeState(content, path, kStateFormat);
  common::Reader rd(payload, path, kStateFormat);
  CheckShape(rd);
  // Read everything into copies first, so that a failure leaves the agent as it was.
  Eigen::VectorXf params;
  rd.GetMatrix(params, layout_.size, 1);
  common::Adam adam = critic_adam_;
  const Eigen::Index critic_size = layout_.size - critic_offset_;
  adam.step = rd.Get<std::int64_t>();
  rd.GetMatrix(adam.exp_avg, critic_size, 1);
  rd.GetMatrix(adam.exp_avg_sq, critic_size, 1);
  common::RunningMeanStd obs_rms = common::GetStats(rd, obs_size_);
  common::RewardScaler scaler = reward_scaler_;
  scaler.rms = common::GetStats(rd, 1);
  rd.GetMatrix(scaler.discounted, num_envs_, 1);
  const Rng::State rng_state = common::GetRng(rd);
  const auto update = rd.Get<std::int64_t>();
  common::Rollout r = rollout_.Read(rd);
  rd.Finish();

  params_ = std::move(params);
  critic_adam_ = std::move(adam);
  obs_rms_ = std::move(obs_rms);
  reward_scaler_ = std::move(scaler);
  rng_.set_state(rng_state);
  update_ = update;
  rollout_ = std::move(r);
  acting_.packed_valid = false;
}

}  // namespace spotter::agents

SPOTTER_PLUGIN(spotter::agents::Trpo, kAgent, "trpo", "1.0.0",
               "Trust Region Policy Optimization (sb3-contrib's TRPO), Categorical or Gaussian "
               "policy")
