#include "random_agent.h"

#include <fstream>

#include "spotter/error.h"
#include "spotter/plugin.h"

namespace spotter::agents {

ParamSchema RandomAgent::Schema() {
  return ParamSchema().Int("num_envs", 1, "", "env instances stepped side by side").Range(1, 1024);
}

RandomAgent::RandomAgent(const ParamValues& values)
    : num_envs_(static_cast<int>(values.GetInt("num_envs"))) {}

void RandomAgent::Initialize(const AgentSetup& setup) {
  action_space_ = setup.action_space;
  rng_.Seed(setup.seed);
}

void RandomAgent::Act(const Eigen::MatrixXd& observations, bool /*deterministic*/,
                      Eigen::MatrixXd& actions) {
  if (!action_space_) throw ContractError("agent 'random': Act() before Initialize()");
  // One independent draw per env instance, in column order.
  actions.resize(FlatSize(*action_space_), observations.cols());
  for (Eigen::Index i = 0; i < observations.cols(); ++i) {
    SampleInto(*action_space_, rng_, sample_);
    actions.col(i) = sample_;
  }
}

bool RandomAgent::Observe(const TransitionBatch& /*batch*/) { return false; }

std::vector<Metric> RandomAgent::Update() { return {}; }

void RandomAgent::Save(const std::filesystem::path& dir) const {
  // The generator state is all there is to save.
  const auto st = rng_.state();
  std::ofstream out(dir / "random_agent.txt");
  out << "spotter-random-agent 1\n";
  for (auto word : st.s) out << word << '\n';
  out << st.has_spare_normal << '\n';
  out.precision(17);
  out << st.spare_normal << '\n';
  if (!out)
    throw Error("agent 'random': cannot write '" + (dir / "random_agent.txt").string() + "'");
}

void RandomAgent::Load(const std::filesystem::path& dir) {
  const auto file = dir / "random_agent.txt";
  std::ifstream in(file);
  std::string magic;
  int version = 0;
  Rng::State st{};
  in >> magic >> version;
  for (auto& word : st.s) in >> word;
  in >> st.has_spare_normal >> st.spare_normal;
  if (!in || magic != "spotter-random-agent" || version != 1) {
    throw Error("agent 'random': '" + file.string() + "' is missing or not a random-agent state");
  }
  rng_.set_state(st);
}

}  // namespace spotter::agents

SPOTTER_PLUGIN(spotter::agents::RandomAgent, kAgent, "random", "1.0.0",
               "Uniformly random actions from a seeded generator; learns nothing")
