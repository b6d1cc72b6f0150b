// spotter check NAME|FILE.so [--kind KIND] [--set PREFIX.KEY=VALUE]... [--failures] : the
// conformance checks of the plugin's kind (the code the ctest suites run), one line per check:
// pass, fail with the reason, or skip with why. Boundaries and interventions also run the
// pairing checks on every env they meet. --set builds the plugin checked with those settings
// over its defaults; --failures prints only the failing checks. Exit status 1 when any check
// fails.
//
// Each check runs in a forked child process that reports its result through a pipe, so that a
// plugin that crashes (or exits) fails that check, named, and the others still run;
// --in-process runs them all in this process instead (for a debugger).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <filesystem>
#include <functional>
#include <iostream>

#include "cli.h"
#include "spotter/conformance.h"

namespace spotter::cli {
namespace {

constexpr const char* kUsage =
    "usage: spotter check NAME|FILE.so [--kind KIND] [--set PREFIX.KEY=VALUE]... [--failures] "
    "[--in-process] [--plugin-path DIR]...";

struct CheckOptions {
  CommonOptions common;
  std::string target, kind_name;
  std::vector<std::string> sets;
  bool failures_only = false, quiet = false, in_process = false;
};

/// "SIGSEGV" for the signals a crashing plugin dies of, else "signal N".
std::string SignalName(int sig) {
  const std::pair<int, const char*> names[] = {
      {SIGSEGV, "SIGSEGV"}, {SIGABRT, "SIGABRT"}, {SIGBUS, "SIGBUS"},   {SIGFPE, "SIGFPE"},
      {SIGILL, "SIGILL"},   {SIGKILL, "SIGKILL"}, {SIGTERM, "SIGTERM"}, {SIGPIPE, "SIGPIPE"}};
  for (const auto& [n, name] : names) {
    if (n == sig) return name;
  }
  return "signal " + std::to_string(sig);
}

void WriteAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

std::string ReadAll(int fd) {
  std::string out;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return out;
    out.append(buffer, static_cast<std::size_t>(n));
  }
}

/// What the parent makes of a child's exit `status` and its report `data` ("STATUS\nDETAIL").
conformance::Result ChildResult(int status, const std::string& data) {
  using conformance::Status;
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return {Status::kFail,
            "the plugin crashed with signal " + std::to_string(sig) + " (" + SignalName(sig) + ")"};
  }
  const auto newline = data.find('\n');
  if (newline == std::string::npos || newline == 0) {
    return {Status::kFail, "the plugin ended the check's process with exit status " +
                               std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1)};
  }
  const int code = data[0] - '0';
  const Status result = code == 0 ? Status::kPass : code == 1 ? Status::kFail : Status::kSkip;
  return {result, data.substr(newline + 1)};
}

/// Runs `run` in a forked child and returns the result it sends back through a pipe: a crash or
/// an exit in the plugin fails this check only. Runs in this process if it cannot fork.
conformance::Result RunIsolated(const std::function<conformance::Result()>& run, bool in_process) {
  if (in_process) return run();
  std::cout.flush();
  std::cerr.flush();
  int fds[2];
  if (pipe(fds) != 0) return run();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return run();
  }
  if (pid == 0) {
    close(fds[0]);
    const rlimit no_core{0, 0};  // a crash is reported, not dumped (--in-process for a core)
    setrlimit(RLIMIT_CORE, &no_core);
    const conformance::Result r = run();
    WriteAll(fds[1], std::to_string(static_cast<int>(r.status)) + "\n" + r.detail);
    close(fds[1]);
    std::cout.flush();
    std::cerr.flush();
    _exit(0);  // no atexit handlers or static destructors of the plugins in the child
  }
  close(fds[1]);
  const std::string data = ReadAll(fds[0]);
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return ChildResult(status, data);
}

/// The plugins named by the command line: the one of a file, of --kind, or of every kind.
std::vector<const PluginEntry*> FindEntries(const Registry& registry, const CheckOptions& o,
                                            bool is_file) {
  std::vector<const PluginEntry*> entries;
  if (is_file) {
    const auto file = std::filesystem::weakly_canonical(std::filesystem::absolute(o.target));
    for (const auto* e : registry.List()) {
      if (e->file == file) entries.push_back(e);
    }
  } else if (!o.kind_name.empty()) {
    const auto kind = ParsePluginKind(o.kind_name);
    if (!kind) {
      throw UsageError("--kind '" + o.kind_name +
                       "' is not a plugin kind; allowed: env, agent, boundary, intervention");
    }
    entries.push_back(&registry.Find(*kind, o.target));
  } else {
    entries = registry.FindAnyKind(o.target);
    if (entries.empty()) {
      std::string available;
      for (const auto* e : registry.List()) available += (available.empty() ? "" : ", ") + e->name;
      throw PluginError("no plugin named '" + o.target + "'; available: " + available);
    }
  }
  for (auto& e : entries) e = &registry.Load(*e);  // a file that cannot be loaded is an error
  return entries;
}

/// The --set settings split by prefix; a prefix must be the kind of a plugin checked.
PrefixedSettings SplitCheckSettings(const std::vector<std::string>& sets,
                                    const std::vector<const PluginEntry*>& entries) {
  std::vector<std::string> kinds;
  std::string checked, allowed;
  for (const auto* e : entries) {
    kinds.push_back(PluginKindName(e->kind));
    checked += (checked.empty() ? "" : ", ") + Who(e->kind, e->name);
    allowed += (allowed.empty() ? "" : ", ") + kinds.back() + ".KEY";
  }
  for (const auto& text : sets) {
    const std::string prefix = text.substr(0, text.find('.'));
    const bool is_kind = ParsePluginKind(prefix).has_value();
    if (is_kind && std::find(kinds.begin(), kinds.end(), prefix) == kinds.end()) {
      throw UsageError("--set '" + text + "': prefix '" + prefix +
                       "' is not the kind of the plugin checked (" + checked +
                       "); allowed: " + allowed);
    }
  }
  return SplitSettings(sets, kinds);
}

const Settings& SettingsOfKind(const PrefixedSettings& split, PluginKind kind) {
  switch (kind) {
    case PluginKind::kEnv:
      return split.env;
    case PluginKind::kAgent:
      return split.agent;
    case PluginKind::kBoundary:
      return split.boundary;
    case PluginKind::kIntervention:
      break;
  }
  return split.intervention;
}

/// Prints one line per check (only the failures with --failures) and counts them.
class Report {
 public:
  explicit Report(bool failures_only) : failures_only_(failures_only) {}
  void Add(const std::string& name, const conformance::Result& r) {
    (r.status == conformance::Status::kPass   ? passed_
     : r.status == conformance::Status::kFail ? failed_
                                              : skipped_)++;
    if (failures_only_ && r.status != conformance::Status::kFail) return;
    std::cout << conformance::StatusName(r.status) << "  " << name;
    if (!r.detail.empty()) std::cout << ": " << r.detail;
    std::cout << '\n';
  }
  int Finish() const {
    std::cout << passed_ << " passed, " << failed_ << " failed, " << skipped_ << " skipped\n";
    return failed_ > 0 ? 1 : 0;
  }

 private:
  bool failures_only_;
  int passed_ = 0, failed_ = 0, skipped_ = 0;
};

/// The checks of `entry`'s kind and, for a boundary or intervention, those of its pairings.
void CheckPlugin(const Registry& registry, const PluginEntry& entry, const Settings& settings,
                 bool in_process, Report& report) {
  std::cout << Who(entry.kind, entry.name) << " " << entry.version << " (" << entry.file.string()
            << ")\n";
  for (const auto& check : conformance::ChecksFor(entry.kind)) {
    report.Add(check.name,
               RunIsolated([&] { return conformance::Run(check, registry, entry, settings); },
                           in_process));
  }
  if (entry.kind != PluginKind::kBoundary && entry.kind != PluginKind::kIntervention) return;
  for (const auto& p : conformance::Pairings(registry, &entry, settings)) {
    const std::string label = p.boundary->name + " x " + p.intervention->name + " on " +
                              p.env->name + " (" + p.signal + ")";
    for (const auto& check : conformance::PairChecks()) {
      report.Add(label + ": " + check.name,
                 RunIsolated([&] { return conformance::Run(check, registry, p); }, in_process));
    }
  }
}

}  // namespace

int RunCheck(const std::vector<std::string>& args) {
  CheckOptions o;
  po::options_description desc("options");
  desc.add_options()("plugin", po::value(&o.target)->required(),
                     "plugin name or .so file (positional)")(
      "kind", po::value(&o.kind_name), "the kind, when several kinds share the name")(
      "set", po::value(&o.sets)->composing(),
      "PREFIX.KEY=VALUE: a setting of the plugin checked, PREFIX its kind (env, agent, boundary "
      "or intervention); repeatable")("failures,q", po::bool_switch(&o.failures_only),
                                      "print only the failing checks (and the summary)")(
      "quiet", po::bool_switch(&o.quiet), "the same as --failures")(
      "in-process", po::bool_switch(&o.in_process),
      "run the checks in this process, not each in a child process (for a debugger; a crashing "
      "plugin then ends the command)");
  AddCommonOptions(desc, o.common);
  po::positional_options_description positional;
  positional.add("plugin", 1);
  po::variables_map vm;
  if (Parse(args, desc, kUsage, vm, &positional)) return 0;
  // A file is loaded explicitly, so that a file that cannot be loaded fails the check.
  const bool is_file = o.target.size() > 3 && o.target.compare(o.target.size() - 3, 3, ".so") == 0;
  if (is_file) o.common.plugin_paths.push_back(o.target);
  auto registry = LoadRegistry(o.common, std::cerr);
  const std::size_t reported = registry->problems().size();
  const auto entries = FindEntries(*registry, o, is_file);
  const PrefixedSettings split = SplitCheckSettings(o.sets, entries);
  // Settings the plugin rejects are the user's mistake, not a failing check.
  for (const auto* entry : entries) registry->Resolve(*entry, SettingsOfKind(split, entry->kind));

  Report report(o.failures_only || o.quiet);
  for (const auto* entry : entries) {
    CheckPlugin(*registry, *entry, SettingsOfKind(split, entry->kind), o.in_process, report);
  }
  // Plugins that failed to load when the pairings needed them: not silently left out.
  for (std::size_t i = reported; i < registry->problems().size(); ++i) {
    std::cerr << "spotter: warning: " << registry->problems()[i].message << '\n';
  }
  return report.Finish();
}

}  // namespace spotter::cli
