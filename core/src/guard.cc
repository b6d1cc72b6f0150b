#include "spotter/guard_factory.h"

#include "spotter/error.h"
#include "spotter/format.h"

namespace spotter {

Guard::Guard(Env& env, const std::string& env_who, Boundary* boundary,
             const std::string& boundary_who, std::vector<Intervention*> interventions,
             std::vector<std::string> intervention_whos)
    : env_(env),
      env_who_(env_who),
      boundary_who_(boundary_who),
      intervention_whos_(std::move(intervention_whos)),
      boundary_(boundary),
      interventions_(std::move(interventions)) {
  intervention_whos_.resize(interventions_.size(), "intervention");
  if (boundary_ == nullptr) return;
  // Every pairing is checked before the first step.
  boundary_->Bind(env_, env_who);
  const BindContext ctx{env_, env_who, boundary_who, boundary_->signal()};
  for (auto* intervention : interventions_) intervention->Bind(ctx);
  if (!boundary_->ReachableOn(env_)) {
    const SignalInfo& s = env_.signals().at(boundary_->signal());
    warnings_.push_back(boundary_who + " lies outside the failure region of signal '" + s.name +
                        "' of " + env_who + " (episodes end beyond " + FormatDouble(s.fail_below) +
                        " and " + FormatDouble(s.fail_above) + " " + s.unit +
                        "): it can never be touched");
  }
}

GuardFactory::GuardFactory(const Registry& registry, const std::optional<PluginChoice>& boundary,
                           const std::vector<std::string>& interventions,
                           const Settings& intervention_settings) {
  if (!boundary) {
    SPOTTER_THROW_UNLESS(interventions.empty() && intervention_settings.empty(), ParamError,
                         "interventions need a boundary; name one");
    return;
  }
  boundary_ = &registry.Find(PluginKind::kBoundary, boundary->name);
  boundary_values_ = registry.Resolve(*boundary_, boundary->settings);
  std::vector<std::string> names = interventions;
  if (names.empty()) {
    names = Registry::CreateFrom<PluginKind::kBoundary>(*boundary_, boundary_values_)
                ->default_interventions();
  }
  // Each setting goes where it names, or to every intervention that declares its key.
  std::vector<bool> used(intervention_settings.size(), false);
  for (const auto& name : names) {
    const PluginEntry& entry = registry.Find(PluginKind::kIntervention, name);
    Settings settings;
    for (std::size_t k = 0; k < intervention_settings.size(); ++k) {
      const auto& [key, value] = intervention_settings[k];
      const auto dot = key.find('.');
      if (dot != std::string::npos) {
        if (key.substr(0, dot) != name) continue;
        settings.emplace_back(key.substr(dot + 1), value);
        used[k] = true;
      } else if (entry.schema.Find(key) != nullptr) {
        settings.emplace_back(key, value);
        used[k] = true;
      }
    }
    interventions_.push_back(&entry);
    intervention_values_.push_back(registry.Resolve(entry, settings));
  }
  for (std::size_t k = 0; k < used.size(); ++k) {
    if (used[k]) continue;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw ParamError("intervention setting '" + intervention_settings[k].first +
                     "' matches no parameter of the interventions in use (" +
                     (list.empty() ? std::string("none") : list) + ")");
  }
}

GuardFactory::~GuardFactory() {
  guards_.clear();  // guards first: they point at the objects below
  intervention_objects_.clear();
  boundary_objects_.clear();
}

Guard& GuardFactory::Make(Env& env, const std::string& env_who) {
  Boundary* boundary = nullptr;
  std::vector<Intervention*> interventions;
  std::vector<std::string> whos;
  if (boundary_ != nullptr) {
    boundary_objects_.push_back(
        Registry::CreateFrom<PluginKind::kBoundary>(*boundary_, boundary_values_));
    boundary = boundary_objects_.back().get();
    for (std::size_t k = 0; k < interventions_.size(); ++k) {
      intervention_objects_.push_back(Registry::CreateFrom<PluginKind::kIntervention>(
          *interventions_[k], intervention_values_[k]));
      interventions.push_back(intervention_objects_.back().get());
      whos.push_back(Who(PluginKind::kIntervention, interventions_[k]->name));
    }
  }
  guards_.push_back(std::make_unique<Guard>(
      env, env_who, boundary, boundary_ ? Who(PluginKind::kBoundary, boundary_->name) : "",
      std::move(interventions), std::move(whos)));
  return *guards_.back();
}

void Guard::Step(const Eigen::VectorXd& proposed, StepResult& result) {
  record_.proposed = proposed;
  record_.executed = proposed;
  record_.contact = false;
  record_.penalty = 0.0;
  record_.interventions = 0;
  record_.signal_value = 0.0;
  // 1. The boundary looks at the current state, before the step.
  if (boundary_ != nullptr) {
    const auto contact = CallPlugin(boundary_who_, "Check", [&] { return boundary_->Check(env_); });
    if (contact) {
      record_.contact = true;
      record_.signal_value = contact->value;
      record_.penalty = contact->penalty;
      // 2. Interventions in the order given; each sees the action the previous one left.
      for (std::size_t k = 0; k < interventions_.size(); ++k) {
        CallPlugin(intervention_whos_[k], "Apply",
                   [&] { interventions_[k]->Apply(*contact, env_, record_.executed); });
        ++record_.interventions;
      }
    }
  }
  // 3. The env steps with what is executed; its reward stays the task reward.
  CallPlugin(env_who_, "Step", [&] { env_.Step(record_.executed, result); });
}

}  // namespace spotter
