#include "a2c.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "gae.h"
#include "spotter/error.h"
#include "spotter/io.h"
#include "spotter/plugin.h"
#include "state_file.h"

namespace spotter::agents {
namespace {

constexpr const char* kWho = "agent 'a2c'";
constexpr const char* kStateFile = "a2c_state.bin";
constexpr common::StateFormat kStateFormat{kWho, "A2C state", "spotter-a2c-state\n", 1};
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

/// The value loss vf_coef mean((V - R)^2) through the critic; returns mean((V - R)^2).
double ValuePart(const common::NetLayout& layout, const float* params, const a2c::Batch& batch,
                 const a2c::LossConfig& config, float* grads, a2c::Work& work) {
  const Eigen::Index m = batch.obs.cols();
  const double inv_m = 1.0 / double(m);
  common::MlpForward(layout.critic, params, batch.obs, work.critic);
  work.d_critic.resize(1, m);
  double value_loss = 0.0;
  for (Eigen::Index j = 0; j < m; ++j) {
    const double diff = double(work.critic.output(0, j)) - double(batch.returns[j]);
    value_loss += diff * diff * inv_m;
    work.d_critic(0, j) = static_cast<float>(2.0 * config.vf_coef * diff * inv_m);
  }
  common::MlpBackward(layout.critic, params, batch.obs, work.critic, work.d_critic, grads,
                      work.scratch);
  return value_loss;
}

/// The policy gradient term -mean(A log pi) and the entropy bonus -ent_coef mean(H), through
/// the actor and the log-std.
a2c::LossStats PolicyPart(const common::NetLayout& layout, const float* params,
                          const a2c::Batch& batch, const a2c::LossConfig& config, float* grads,
                          a2c::Work& work) {
  const Eigen::Index m = batch.obs.cols();
  const double inv_m = 1.0 / double(m);
  a2c::LossStats stats;
  common::MlpForward(layout.actor, params, batch.obs, work.actor);
  const Eigen::VectorXf adv =
      config.normalize_advantage ? common::NormalizeAdvantages(batch.advantages) : batch.advantages;
  const Eigen::MatrixXf& out = work.actor.output;  // logits or mean, (A x M)
  const Eigen::Index a_dim = out.rows();
  work.d_actor.resize(a_dim, m);
  Eigen::VectorXd log_std, sigma, d_log_std;
  double gaussian_entropy = 0.0;  // sum_d (0.5 + 0.5 log 2 pi + log_std_d), for every sample
  if (!layout.discrete) {
    log_std = Eigen::Map<const Eigen::VectorXf>(params + layout.log_std, a_dim).cast<double>();
    sigma = log_std.array().exp();
    d_log_std = Eigen::VectorXd::Zero(a_dim);
    gaussian_entropy = (0.5 + kHalfLog2Pi + log_std.array()).sum();
  }
  Eigen::VectorXd logp(a_dim), p(a_dim);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double c = -double(adv[j]) * inv_m;  // d L / d log pi(a_j|s_j)
    double new_logp = 0.0, entropy = gaussian_entropy;
    if (layout.discrete) {
      // log-softmax; d log pi_a / d z_k = [k = a] - p_k; d H / d z_k = -p_k (log p_k + H).
      const auto z = out.col(j).cast<double>();
      const double max = z.maxCoeff();
      logp = z.array() - (max + std::log((z.array() - max).exp().sum()));
      p = logp.array().exp();
      entropy = -(p.array() * logp.array()).sum();
      const auto action = static_cast<Eigen::Index>(batch.actions(0, j));
      new_logp = logp[action];
      for (Eigen::Index k = 0; k < a_dim; ++k) {
        work.d_actor(k, j) =
            static_cast<float>(c * ((k == action ? 1.0 : 0.0) - p[k]) +
                               config.ent_coef * inv_m * p[k] * (logp[k] + entropy));
      }
    } else {
      // sum_d -z_d^2 / 2 - log sigma_d - 0.5 log 2 pi with z = (a - mu) / sigma;
      // d log pi / d mu_d = z_d / sigma_d; d log pi / d log sigma_d = z_d^2 - 1.
      for (Eigen::Index d = 0; d < a_dim; ++d) {
        const double zd = (double(batch.actions(d, j)) - double(out(d, j))) / sigma[d];
        new_logp += -0.5 * zd * zd - log_std[d] - kHalfLog2Pi;
        work.d_actor(d, j) = static_cast<float>(c * zd / sigma[d]);
        d_log_std[d] += c * (zd * zd - 1.0);
      }
    }
    stats.policy_loss += -double(adv[j]) * new_logp * inv_m;
    stats.entropy += entropy * inv_m;
  }
  common::MlpBackward(layout.actor, params, batch.obs, work.actor, work.d_actor, grads,
                      work.scratch);
  if (!layout.discrete) {  // d H / d log sigma_d = 1
    Eigen::Map<Eigen::VectorXf>(grads + layout.log_std, a_dim) =
        (d_log_std.array() - config.ent_coef).cast<float>().matrix();
  }
  return stats;
}

}  // namespace

namespace a2c {

LossStats Gradient(const common::NetLayout& layout, const float* params, const Batch& batch,
                   const LossConfig& config, float* grads, Work& work) {
  LossStats stats = PolicyPart(layout, params, batch, config, grads, work);
  stats.value_loss = ValuePart(layout, params, batch, config, grads, work);
  return stats;
}

}  // namespace a2c

ParamSchema A2c::Schema() {
  return ParamSchema()
      .Int("num_envs", 1, "", "env instances stepped side by side (SB3's n_envs)")
      .Range(1, 4096)
      .Int("n_steps", 5, "", "steps of each env instance per rollout (one update each)")
      .Range(1, 1000000)
      .Double("learning_rate", 7e-4, "", "learning rate (the start value when linear)")
      .Range(0, 1)
      .Choice("lr_schedule", "constant", {"constant", "linear"},
              "constant, or linear to 0 over the planned steps (the Zoo's lin_<value>)")
      .Double("gamma", 0.99, "", "discount factor")
      .Range(0, 1)
      .Double("gae_lambda", 1.0, "", "GAE lambda (1: n-step returns, SB3's A2C default)")
      .Range(0, 1)
      .Double("ent_coef", 0.0, "", "entropy bonus coefficient")
      .Range(0, 10)
      .Double("vf_coef", 0.5, "", "value loss coefficient (the loss is mean((R - V)^2))")
      .Range(0, 100)
      .Double("max_grad_norm", 0.5, "", "global gradient norm clip (0: no clipping)")
      .Range(0, 1e6)
      .Bool("normalize_advantage", false, "normalize the rollout's advantages (mean 0, std 1)")
      .Bool("use_rms_prop", true, "RMSprop (SB3's A2C default), else Adam")
      .Double("rms_prop_alpha", 0.99, "", "RMSprop's smoothing constant alpha")
      .Range(0, 1)
      .Double("rms_prop_eps", 1e-5, "", "RMSprop's epsilon, added to the root (SB3's 1e-5)")
      .Range(0, 1)
      .Double("adam_eps", 1e-5, "", "Adam's epsilon (SB3's 1e-5) when use_rms_prop is false")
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

A2c::A2c(const ParamValues& values)
    : num_envs_(static_cast<int>(values.GetInt("num_envs"))),
      n_steps_(static_cast<int>(values.GetInt("n_steps"))),
      learning_rate_(values.GetDouble("learning_rate")),
      linear_lr_(values.GetString("lr_schedule") == "linear"),
      gamma_(values.GetDouble("gamma")),
      gae_lambda_(values.GetDouble("gae_lambda")),
      loss_{values.GetDouble("ent_coef"), values.GetDouble("vf_coef"),
            values.GetBool("normalize_advantage")},
      max_grad_norm_(values.GetDouble("max_grad_norm")),
      rms_prop_(values.GetBool("use_rms_prop")),
      rms_prop_alpha_(values.GetDouble("rms_prop_alpha")),
      rms_prop_eps_(values.GetDouble("rms_prop_eps")),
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

void A2c::RequireInitialized(const char* call) const {
  if (!initialized_) throw ContractError(std::string(kWho) + ": " + call + " before Initialize()");
}

void A2c::Initialize(const AgentSetup& setup) {
  const common::SpaceSizes sizes = common::ReadSpaces(kWho, setup);
  space_ = sizes.space;
  obs_size_ = sizes.observation;
  const int outputs = sizes.outputs;
  common::SingleThreadBlas();
  rng_.Seed(setup.seed);
  layout_ = common::MakeNetLayout(obs_size_, outputs, space_.discrete, hidden_, activation_);
  params_ = Eigen::VectorXf::Zero(layout_.size);
  grads_ = Eigen::VectorXf::Zero(layout_.size);
  common::InitializeNet(layout_, init_log_std_, rng_, params_.data(), init_);
  rms_prop_state_.Reset(layout_.size);
  rms_prop_state_.alpha = rms_prop_alpha_;
  rms_prop_state_.eps = rms_prop_eps_;
  adam_.Reset(layout_.size);
  adam_.eps = adam_eps_;
  total_steps_ = std::max<std::int64_t>(0, setup.total_steps);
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

void A2c::Act(const Eigen::MatrixXd& observations, bool deterministic, Eigen::MatrixXd& actions) {
  RequireInitialized("Act()");
  if (observations.rows() != obs_size_) {
    throw ContractError(std::string(kWho) + ": Act() got observations of " +
                        std::to_string(observations.rows()) + " entries; the space has " +
                        std::to_string(obs_size_));
  }
  acting_.Act(kWho, params_.data(), num_envs_, rng_, observations, deterministic, actions);
}

bool A2c::Observe(const TransitionBatch& batch) {
  RequireInitialized("Observe()");
  // The (scaled) rewards, the episode ends, and the observations to bootstrap from, normalized
  // now with this step's statistics (rollout.h).
  return rollout_.Observe(kWho, batch, reward_scaler_,
                          [this](const auto& column, auto out) { acting_.Normalize(column, out); });
}

double A2c::LearningRate() const {
  // SB3's linear schedule: lr * progress_remaining, 1 - (steps done after this rollout) / total.
  if (!linear_lr_ || total_steps_ <= 0) return learning_rate_;
  const double done = double(update_ + 1) * double(n_steps_) * double(num_envs_);
  return learning_rate_ * std::max(0.0, 1.0 - done / double(total_steps_));
}

std::vector<Metric> A2c::Update() {
  RequireInitialized("Update()");
  if (rollout_.step < n_steps_) return {};
  const int n = n_steps_ * num_envs_;
  common::Rollout& r = rollout_;
  // V(s_t) of the rollout and V(s'_t) (rollout.h).
  r.Values(layout_.critic, params_.data(), value_trace_, x_, values_, next_values_);
  // Advantages and returns (gae.h): with gae_lambda 1 the n-step returns
  // R_t = r_t + gamma r_{t+1} + ... + gamma^k V(s_{t+k}), bootstrapped at the rollout's end.
  a2c::Batch& b = batch_;
  b.advantages.resize(n);
  b.returns.resize(n);
  common::ComputeGae(n_steps_, num_envs_, gamma_, gae_lambda_, r.rewards.data(), values_.data(),
                     next_values_.data(), r.terminated.data(), r.truncated.data(),
                     b.advantages.data(), b.returns.data());
  b.obs = r.obs;
  b.actions = r.actions;
  const double lr = LearningRate();
  // One gradient step on the whole rollout: the loss and its gradient (a2c::Gradient), the
  // global norm clipped to max_grad_norm, then RMSprop or Adam.
  const a2c::LossStats stats =
      a2c::Gradient(layout_, params_.data(), b, loss_, grads_.data(), work_);
  const double grad_norm = common::ClipGradNorm(grads_.data(), layout_.size, max_grad_norm_);
  if (rms_prop_) {
    rms_prop_state_.Step(params_.data(), grads_.data(), lr);
  } else {
    adam_.Step(params_.data(), grads_.data(), lr);
  }
  acting_.packed_valid = false;
  ++update_;
  const double explained = common::ExplainedVariance(b.returns, values_);
  r.step = 0;
  return {{"charts/learning_rate", lr},
          {"losses/value_loss", stats.value_loss},
          {"losses/policy_loss", stats.policy_loss},
          {"losses/entropy", stats.entropy},
          {"losses/grad_norm", grad_norm},
          {"losses/explained_variance", explained}};
}

void A2c::Save(const std::filesystem::path& dir) const {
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
  // Weights, both optimizers, statistics, generator, counters.
  w.PutMatrix(params_);
  w.Put(rms_prop_state_.step);
  w.PutMatrix(rms_prop_state_.square_avg);
  w.Put(adam_.step);
  w.PutMatrix(adam_.exp_avg);
  w.PutMatrix(adam_.exp_avg_sq);
  common::PutStats(w, obs_rms_);
  common::PutStats(w, reward_scaler_.rms);
  w.PutMatrix(reward_scaler_.discounted);
  common::PutRng(w, rng_);
  w.Put(update_);
  rollout_.Write(w);  // as it stands, including a pending step
  WriteFileAtomic(dir / kStateFile, common::FrameState(w.out, kStateFormat));
}

void A2c::CheckShape(common::Reader& rd) const {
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

void A2c::Load(const std::filesystem::path& dir) {
  RequireInitialized("Load()");
  const std::string path = (dir / kStateFile).string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(std::string(kWho) + ": cannot read '" + path + "'");
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string payload = common::UnframeState(content, path, kStateFormat);
  common::Reader rd(payload, path, kStateFormat);
  CheckShape(rd);
  // Read everything into copies first, so that a failure leaves the agent as it was.
  const auto size = layout_.size;
  Eigen::VectorXf params;
  rd.GetMatrix(params, size, 1);
  common::RmsProp rms_prop = rms_prop_state_;
  rms_prop.step = rd.Get<std::int64_t>();
  rd.GetMatrix(rms_prop.square_avg, size, 1);
  common::Adam adam = adam_;
  adam.step = rd.Get<std::int64_t>();
  rd.GetMatrix(adam.exp_avg, size, 1);
  rd.GetMatrix(adam.exp_avg_sq, size, 1);
  common::RunningMeanStd obs_rms = common::GetStats(rd, obs_size_);
  common::RewardScaler scaler = reward_scaler_;
  scaler.rms = common::GetStats(rd, 1);
  rd.GetMatrix(scaler.discounted, num_envs_, 1);
  const Rng::State rng_state = common::GetRng(rd);
  const auto update = rd.Get<std::int64_t>();
  common::Rollout r = rollout_.Read(rd);
  rd.Finish();

  params_ = std::move(params);
  rms_prop_state_ = std::move(rms_prop);
  adam_ = std::move(adam);
  obs_rms_ = std::move(obs_rms);
  reward_scaler_ = std::move(scaler);
  rng_.set_state(rng_state);
  update_ = update;
  rollout_ = std::move(r);
  acting_.packed_valid = false;
}

}  // namespace spotter::agents

SPOTTER_PLUGIN(spotter::agents::A2c, kAgent, "a2c", "1.0.0",
               "Synchronous advantage actor-critic (Stable-Baselines3's A2C), Categorical or "
               "Gaussian policy")
