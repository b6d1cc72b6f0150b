#include "constant_agent.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "spotter/error.h"
#include "spotter/format.h"
#include "spotter/io.h"
#include "spotter/plugin.h"

namespace spotter::agents {
namespace {

constexpr const char* kWho = "agent 'constant'";
constexpr const char* kStateFile = "constant_agent.txt";
constexpr const char* kMagic = "spotter-constant-agent";

/// The default action: the middle of each Box entry's bounds (zero when both are infinite, and
/// zero moved into the bounds when one side is open), index 0 of a Discrete space.
Eigen::VectorXd DefaultAction(const Space& space) {
  if (const auto* d = std::get_if<Discrete>(&space)) {
    return Eigen::VectorXd::Constant(1, static_cast<double>(d->start));
  }
  const auto& box = std::get<Box>(space);
  Eigen::VectorXd action(box.size());
  for (Eigen::Index i = 0; i < box.size(); ++i) {
    const double lo = box.low[i], hi = box.high[i];
    if (std::isfinite(lo) && std::isfinite(hi)) {
      action[i] = lo + 0.5 * (hi - lo);
    } else {
      action[i] = std::min(std::max(0.0, lo), hi);
    }
  }
  return action;
}

std::string Bounds(double lo, double hi) {
  return "[" + FormatDouble(lo) + ", " + FormatDouble(hi) + "]";
}

/// The numbers of `value` and what a `space` accepts, or a ParamError naming the key.
Eigen::VectorXd ActionFrom(const std::string& text, const std::vector<double>& values,
                           const Space& space) {
  const std::string head = std::string(kWho) + ": action '" + text + "'";
  if (const auto* d = std::get_if<Discrete>(&space)) {
    const std::string allowed = "; allowed: one index in [0, " + std::to_string(d->n - 1) +
                                "] of " + Describe(space) + " (the action start + index)";
    if (values.size() != 1) {
      throw ParamError(head + " has " + std::to_string(values.size()) + " values" + allowed);
    }
    const double index = values[0];
    if (!std::isfinite(index) || index != std::floor(index)) {
      throw ParamError(head + " is not an integer index" + allowed);
    }
    if (index < 0 || index > static_cast<double>(d->n - 1)) {
      throw ParamError(head + " is out of range" + allowed);
    }
    return Eigen::VectorXd::Constant(1, static_cast<double>(d->start) + index);
  }
  const auto& box = std::get<Box>(space);
  const auto n = static_cast<std::size_t>(box.size());
  if (values.size() != 1 && values.size() != n) {
    throw ParamError(head + " has " + std::to_string(values.size()) + " values for " +
                     Describe(space) + "; allowed: 1 value (used for every entry) or " +
                     std::to_string(n) + " comma-separated values");
  }
  Eigen::VectorXd action(box.size());
  for (Eigen::Index i = 0; i < box.size(); ++i) {
    const double v = values.size() == 1 ? values[0] : values[static_cast<std::size_t>(i)];
    const double lo = box.low[i], hi = box.high[i];
    if (!std::isfinite(v) || v < lo || v > hi) {
      throw ParamError(head + ": entry " + std::to_string(i) + " is " + FormatDouble(v) +
                       "; allowed: a finite value in " + Bounds(lo, hi) + " (" + Describe(space) +
                       ")");
    }
    // A float32 box holds float values; rounding to the nearest float stays inside float bounds.
    action[i] = box.dtype == Dtype::kFloat32 ? static_cast<double>(static_cast<float>(v)) : v;
    action[i] = std::min(std::max(action[i], lo), hi);
  }
  return action;
}

}  // namespace

ParamSchema ConstantAgent::Schema() {
  return ParamSchema()
      .String("action", "",
              "the action, comma-separated: one value per entry or one for all (Box), an index "
              "(Discrete); empty: the middle of each Box bound, index 0")
      .Int("num_envs", 1, "", "env instances stepped side by side")
      .Range(1, 1024);
}

ConstantAgent::ConstantAgent(const ParamValues& values)
    : num_envs_(static_cast<int>(values.GetInt("num_envs"))), text_(values.GetString("action")) {
  // The numbers are checked here; whether they fit the action space, at Initialize().
  for (const std::string& item : SplitList(text_)) {
    const char* first = item.data();
    const char* last = item.data() + item.size();
    if (first != last && *first == '+') ++first;
    double v = 0;
    const auto [end, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || end != last) {
      throw ParamError(std::string(kWho) + ": action '" + text_ + "': '" + item +
                       "' is not a number; allowed: comma-separated numbers, or empty for the "
                       "middle of the action space");
    }
    values_.push_back(v);
  }
}

void ConstantAgent::Initialize(const AgentSetup& setup) {
  action_ = values_.empty() ? DefaultAction(setup.action_space)
                            : ActionFrom(text_, values_, setup.action_space);
}

void ConstantAgent::Act(const Eigen::MatrixXd& observations, bool /*deterministic*/,
                        Eigen::MatrixXd& actions) {
  if (!action_) throw ContractError("agent 'constant': Act() before Initialize()");
  actions = action_->replicate(1, observations.cols());
}

bool ConstantAgent::Observe(const TransitionBatch& /*batch*/) { return false; }

std::vector<Metric> ConstantAgent::Update() { return {}; }

void ConstantAgent::Save(const std::filesystem::path& dir) const {
  // Nothing changes while it acts: the file records the action, so that a checkpoint is only
  // loaded into an agent that plays the same one.
  if (!action_) throw ContractError("agent 'constant': Save() before Initialize()");
  WriteFileAtomic(dir / kStateFile, std::string(kMagic) + " 1\n" + FormatVector(*action_) + "\n");
}

void ConstantAgent::Load(const std::filesystem::path& dir) {
  if (!action_) throw ContractError("agent 'constant': Load() before Initialize()");
  const auto file = dir / kStateFile;
  std::ifstream in(file);
  std::string magic, version, saved;
  std::getline(in >> magic >> version >> std::ws, saved);
  if (!in || magic != kMagic || version != "1") {
    throw Error(std::string(kWho) + ": '" + file.string() +
                "' is missing or not a constant-agent state");
  }
  if (saved != FormatVector(*action_)) {
    throw Error(std::string(kWho) + ": '" + file.string() + "' was saved acting " + saved +
                "; this agent acts " + FormatVector(*action_));
  }
}

}  // namespace spotter::agents

SPOTTER_PLUGIN(spotter::agents::ConstantAgent, kAgent, "constant", "1.0.0",
               "One fixed action (default: the middle of the action space); learns nothing")
