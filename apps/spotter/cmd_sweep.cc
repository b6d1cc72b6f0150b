// spotter sweep FILE.yaml [--jobs N] [--shard I/N] [--out DIR] [--seeds N] [--list]
//
// Runs every (setting, seed) of a sweep file's grid that belongs to this process's slice, each in
// its own folder DIR/ENV/ID (ID: a stable hash of the run's resolved configuration), `--jobs` at a
// time as separate `spotter` processes. A finished run (its DONE marker) is skipped, a partial one
// is resumed from its checkpoint; a failed run is reported and the others go on. The slice is
// --shard I/N, else the MPI rank (under mpirun) and the Slurm array task. See docs/sweeps.md.
//
// The hidden command `spotter __sweep-run RUN_DIR SHARD -- train ARGS...` is what each child
// process runs: it locks the run folder (fcntl), decides between skip, resume and a fresh start,
// trains in-process and writes the DONE marker.
#include <fcntl.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli.h"
#include "spotter/env.h"
#include "spotter/format.h"
#include "spotter/guard_factory.h"
#include "spotter/io.h"
#include "sweep.h"

#ifdef SPOTTER_WITH_MPI
#include <mpi.h>
#endif

extern char** environ;

namespace spotter::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using sweep::Run;
using sweep::Setting;
using sweep::SweepFile;

constexpr int kLockedExit = 75;  // the child found the run locked by another process
constexpr const char* kDoneFile = "DONE";
constexpr const char* kLockFile = ".lock";

std::atomic<int> g_sweep_stop{0};
void OnSweepSignal(int signal) { g_sweep_stop.store(signal); }

std::string Now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string Host() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string Clock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  std::ostringstream o;
  if (s >= 3600)
    o << s / 3600 << ":" << std::setw(2) << std::setfill('0') << (s % 3600) / 60;
  else
    o << s / 60;
  o << ":" << std::setw(2) << std::setfill('0') << s % 60;
  return o.str();
}

std::string LastLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    // Progress lines drawn in place end in \r; keep the last real line.
    if (!line.empty()) last = line;
  }
  const auto cr = last.find_last_of('\r');
  if (cr != std::string::npos) last = last.substr(cr + 1);
  return last.empty() ? "(no output)" : last;
}

bool HasCheckpoint(const fs::path& run) {
  return fs::exists(run / "checkpoints" / "latest" / "trainer.json") ||
         fs::exists(run / "checkpoints" / ".latest.old" / "trainer.json");
}

/// Is the run folder's lock held by a live process? Its pid, if so (F_GETLK: the kernel's word,
/// so a lock of a dead process never counts).
std::optional<pid_t> LockHolder(const fs::path& run) {
  const int fd = ::open((run / kLockFile).c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  std::optional<pid_t> holder;
  if (::fcntl(fd, F_GETLK, &fl) == 0 && fl.l_type != F_UNLCK) holder = fl.l_pid;
  ::close(fd);
  return holder;
}

json SettingsJson(const SweepFile& file, const Setting& s, const Run& r,
                  const sweep::Shard& shard) {
  json j;
  j["sweep_file"] = file.path.string();
  j["env"] = s.env();
  j["setting"] = s.label;
  j["panel"] = s.panel;
  j["setting_id"] = s.id;
  j["setting_index"] = s.index;
  j["block"] = s.block;
  j["baseline"] = s.baseline;
  j["seed"] = r.seed;
  j["run_id"] = r.id;
  j["run_index"] = r.index;
  j["runs_in_sweep"] = file.runs.size();
  j["shard"] = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  j["threshold"] = file.threshold ? json(*file.threshold) : json(nullptr);
  json a = json::array();
  for (const auto& [k, v] : s.assignments) a.push_back({k, v});
  j["assignments"] = a;
  j["config"] = json::parse(sweep::CanonicalText(s.config, r.seed));
  return j;
}

/// Checks every setting against the plugins before anything runs: names, keys, values, pairing.
void Validate(const Registry& registry, const SweepFile& file) {
  for (const auto& s : file.settings) {
    const std::string where = "sweep file '" + file.path.string() + "': setting '" + s.label + "'";
    try {
      for (const char* key :
           {"steps", "eval-every", "eval-episodes", "threads", "checkpoint-every"}) {
        auto it = s.config.scalars.find(key);
        if (it == s.config.scalars.end()) continue;
        long long v = 0;
        const std::string& t = it->second;
        const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
        if (r.ec != std::errc() || r.ptr != t.data() + t.size() || v < 0) {
          throw UsageError(std::string("'") + key + "' = '" + t +
                           "' is not a non-negative whole number");
        }
      }
      std::vector<std::string> sets;
      for (const auto& [k, v] : s.config.sets) sets.push_back(k + "=" + v);
      const auto split = SplitSettings(sets, {"env", "agent", "boundary", "intervention"});
      const std::string env_name = s.config.scalars.at("env");
      const std::string agent_name = s.config.scalars.at("agent");
      registry.Resolve(registry.Find(PluginKind::kEnv, env_name), split.env);
      registry.Resolve(registry.Find(PluginKind::kAgent, agent_name), split.agent);
      std::optional<PluginChoice> boundary;
      if (s.config.scalars.count("boundary")) {
        boundary = PluginChoice{s.config.scalars.at("boundary"), split.boundary};
      } else if (!split.boundary.empty()) {
        throw UsageError("boundary." + split.boundary[0].first + " is set without a boundary");
      }
      GuardFactory guards(registry, boundary, s.config.interventions, split.intervention);
      auto env = registry.Create<PluginKind::kEnv>(env_name, split.env);
      guards.Make(*env, Who(PluginKind::kEnv, env_name));
    } catch (const UsageError& e) {
      throw UsageError(where + ": " + e.what());
    } catch (const ParamError& e) {
      throw UsageError(where + ": " + e.what());
    } catch (const PluginError& e) {
      throw UsageError(where + ": " + e.what());
    } catch (const CompatibilityError& e) {
      throw UsageError(where + ": " + e.what());
    }
  }
}

/// The slice of this process: --shard, else MPI rank x Slurm array task.
struct Slice {
  sweep::Shard shard;
  std::string source;  // "--shard", "MPI", "Slurm", "Slurm x MPI", "whole grid"
};

#ifdef SPOTTER_WITH_MPI
/// MPI_Init when started by mpirun (and only then: a singleton MPI_Init is slow and can fail in
/// containers); MPI_Finalize on every way out.
class MpiSession {
 public:
  MpiSession() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
      if (std::getenv(v) != nullptr) launched_ = true;
    }
    if (!launched_) return;
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() {
    if (launched_) {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (!finalized) MPI_Finalize();
    }
  }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool launched_ = false;
  int rank_ = 0, size_ = 1;
};
#else
/// Without MPI at build time, mpirun's own variables still give the rank (OpenMPI, MPICH).
class MpiSession {
 public:
  MpiSession() {
    const char* r = std::getenv("OMPI_COMM_WORLD_RANK");
    const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
    if (r == nullptr || n == nullptr) {
      r = std::getenv("PMI_RANK");
      n = std::getenv("PMI_SIZE");
    }
    if (r != nullptr && n != nullptr) {
      rank_ = std::atoi(r);
      size_ = std::max(1, std::atoi(n));
    }
  }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};
#endif

Slice ChooseSlice(const std::string& shard_text, const MpiSession& mpi) {
  if (!shard_text.empty()) return {sweep::ParseShard(shard_text), "--shard"};
  const auto slurm = sweep::SlurmShard([](const char* n) { return std::getenv(n); });
  const int k = mpi.size(), r = mpi.rank();
  if (slurm && k > 1) {
    return {{slurm->index * k + r, slurm->count * k}, "Slurm array task x MPI rank"};
  }
  if (slurm) return {*slurm, "Slurm array task"};
  if (k > 1) return {{r, k}, "MPI rank"};
  return {{0, 1}, "whole grid"};
}

/// The environment of a child: ours without the launchers' variables (a child is not an MPI
/// process), with the parent's pid for its death signal.
std::vector<std::string> ChildEnvironment() {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string v = *e;
    bool drop = false;
    for (const char* p : {"OMPI_", "PMIX_", "PMI_", "OPAL_", "SPOTTER_SWEEP_PARENT="}) {
      drop = drop || v.rfind(p, 0) == 0;
    }
    if (!drop) env.push_back(v);
  }
  env.push_back("SPOTTER_SWEEP_PARENT=" + std::to_string(::getpid()));
  return env;
}

pid_t Spawn(const std::vector<std::string>& argv, const std::vector<std::string>& envp,
            const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> a, e;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  for (const auto& s : envp) e.push_back(const_cast<char*>(s.c_str()));
  e.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, a.data(), e.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error(std::string("cannot start a run process: ") + std::strerror(rc));
  return pid;
}

struct Child {
  pid_t pid;
  std::size_t run;  // index into the slice's runs
  std::chrono::steady_clock::time_point start;
  bool resumed;
};

}  // namespace

int RunSweep(const std::vector<std::string>& args) {
  CommonOptions common;
  std::string file, shard_text, out, seeds_text;
  int jobs = 1;
  bool list = false;
  po::options_description desc("options");
  desc.add_options()("file", po::value(&file), "sweep file (positional)")(
      "jobs,j", po::value(&jobs)->default_value(1), "runs at a time, each its own process")(
      "shard", po::value(&shard_text),
      "run slice I/N of the grid only (default: the MPI rank and the Slurm array task, if any)")(
      "out", po::value(&out), "output folder (default sweeps/NAME, NAME the file's stem)")(
      "seeds", po::value(&seeds_text),
      "seeds instead of the file's sweep.seeds: a count N (seeds 1..N) or a list such as 11,12")(
      "list", po::bool_switch(&list),
      "print the runs in order (index, shard, env, id, seed, setting) and exit");
  AddCommonOptions(desc, common);
  po::positional_options_description positional;
  positional.add("file", 1);
  po::variables_map vm;
  if (Parse(args, desc,
            "usage: spotter sweep FILE.yaml [--jobs N] [--shard I/N] [--out DIR] [--seeds N] "
            "[--list]",
            vm, &positional)) {
    return 0;
  }
  if (file.empty()) throw UsageError("no sweep file given; usage: spotter sweep FILE.yaml");
  if (jobs < 1 || jobs > 1024) {
    throw UsageError("--jobs " + std::to_string(jobs) + " is out of range; allowed: 1 to 1024");
  }
  SweepFile loaded = sweep::LoadSweepFile(file);
  if (vm.count("seeds")) sweep::SetSeeds(loaded, seeds_text);
  const SweepFile& sweep = loaded;
  if (out.empty()) out = "sweeps/" + fs::path(file).stem().string();
  MpiSession mpi;
  const Slice slice = ChooseSlice(shard_text, mpi);

  if (list) {
    for (const auto& r : sweep.runs) {
      const Setting& s = sweep.settings[r.setting];
      std::cout << r.index << '\t' << (r.index % slice.shard.count) << '/' << slice.shard.count
                << '\t' << s.env() << '\t' << r.id << '\t' << r.seed << '\t' << s.label << '\n';
    }
    return 0;
  }

  auto registry = LoadRegistry(common, std::cerr);
  Validate(*registry, sweep);

  // The slice's runs, each with its folder and settings.json (written once, atomically).
  std::vector<const Run*> mine;
  for (const auto& r : sweep.runs) {
    if (slice.shard.Contains(r.index)) mine.push_back(&r);
  }
  auto run_dir = [&](const Run& r) {
    return fs::path(out) / sweep.settings[r.setting].env() / r.id;
  };
  for (const Run* r : mine) {
    const fs::path dir = run_dir(*r);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error("cannot create run folder '" + dir.string() + "': " + ec.message());
    if (!fs::exists(dir / "settings.json")) {
      WriteFileAtomic(
          dir / "settings.json",
          SettingsJson(sweep, sweep.settings[r->setting], *r, slice.shard).dump(2) + "\n");
    }
  }

  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const std::string shard_name =
      std::to_string(slice.shard.index) + "/" + std::to_string(slice.shard.count);
  std::cerr << "sweep " << file << ": " << sweep.settings.size() << " settings x "
            << sweep.seeds.size() << " seeds = " << sweep.runs.size() << " runs; slice "
            << shard_name << " (" << slice.source << "): " << mine.size() << " runs, " << jobs
            << " at a time, into " << out << '\n';

  // Run states.
  enum class State { kPending, kRunning, kDone, kFailed, kHeld };
  std::vector<State> state(mine.size(), State::kPending);
  std::deque<std::size_t> queue;
  int done_before = 0;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    if (fs::exists(run_dir(*mine[i]) / kDoneFile)) {
      state[i] = State::kDone;
      ++done_before;
    } else {
      queue.push_back(i);
    }
  }

  std::vector<std::string> plugin_args;
  for (const auto& p : common.plugin_paths) {
    plugin_args.push_back("--plugin-path");
    plugin_args.push_back(p);
  }
  const std::vector<std::string> child_env = ChildEnvironment();
  std::vector<Child> children;
  std::vector<std::size_t> held;  // runs locked by processes we did not start
  int finished_now = 0, failed = 0, resumed = 0;
  double seconds_sum = 0;
  int seconds_n = 0;
  const auto sweep_start = std::chrono::steady_clock::now();
  auto last_draw = sweep_start - std::chrono::seconds(10);
  bool progress_shown = false;

  auto count = [&](State s) { return static_cast<int>(std::count(state.begin(), state.end(), s)); };
  auto progress_text = [&] {
    const int done = count(State::kDone), running = count(State::kRunning);
    const int waiting = count(State::kHeld);
    const int left = static_cast<int>(mine.size()) - done - count(State::kFailed);
    double eta = NAN;
    if (seconds_n > 0) {
      const double mean = seconds_sum / seconds_n;
      eta = mean * std::ceil(static_cast<double>(left) / jobs);
    }
    std::ostringstream o;
    o << "sweep " << done << "/" << mine.size() << " done, " << running << " running, " << failed
      << " failed";
    if (waiting > 0) o << ", " << waiting << " held by other processes";
    o << "  elapsed "
      << Clock(
             std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep_start).count())
      << "  ETA " << Clock(left == 0 ? 0.0 : eta);
    return o.str();
  };
  auto say = [&](const std::string& line) {  // an event line, above the progress line on a tty
    if (tty && progress_shown) std::cerr << "\r\x1b[K";
    std::cerr << line << '\n';
    if (tty && progress_shown) std::cerr << progress_text() << std::flush;
  };
  auto draw = [&](bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (tty) {
      if (force || now - last_draw > std::chrono::milliseconds(500)) {
        std::cerr << '\r' << progress_text() << "\x1b[K" << std::flush;
        progress_shown = true;
        last_draw = now;
      }
    } else if (force) {
      std::cerr << progress_text() << '\n' << std::flush;
    }
  };
  auto describe = [&](std::size_t i) {
    const Run& r = *mine[i];
    return sweep.settings[r.setting].env() + "/" + r.id + " ('" + sweep.settings[r.setting].label +
           "', seed " + std::to_string(r.seed) + ")";
  };

  std::signal(SIGINT, OnSweepSignal);
  std::signal(SIGTERM, OnSweepSignal);
  bool forwarded = false;
  auto last_held_check = std::chrono::steady_clock::now();
  draw(true);

  while (true) {
    const int stop = g_sweep_stop.load();
    if (stop != 0 && !forwarded) {
      for (const auto& c : children) ::kill(c.pid, stop);
      forwarded = true;
      say("sweep: signal " + std::to_string(stop) + ": stopping " +
          std::to_string(children.size()) +
          " running runs at their next step (they stay resumable)");
    }
    // Start runs while there is room.
    while (stop == 0 && static_cast<int>(children.size()) < jobs && !queue.empty()) {
      const std::size_t i = queue.front();
      queue.pop_front();
      const fs::path dir = run_dir(*mine[i]);
      if (fs::exists(dir / kDoneFile)) {
        state[i] = State::kDone;
        continue;
      }
      if (LockHolder(dir)) {
        state[i] = State::kHeld;
        held.push_back(i);
        continue;
      }
      const bool resume = HasCheckpoint(dir);
      std::vector<std::string> argv = {"spotter", "__sweep-run", dir.string(), shard_name, "--"};
      const auto train =
          sweep::TrainArgs(sweep.settings[mine[i]->setting].config, mine[i]->seed, dir);
      argv.insert(argv.end(), train.begin(), train.end());
      argv.insert(argv.end(), plugin_args.begin(), plugin_args.end());
      const pid_t pid = Spawn(argv, child_env, dir / "train.log");
      children.push_back({pid, i, std::chrono::steady_clock::now(), resume});
      state[i] = State::kRunning;
      if (tty) draw(true);
    }
    // Reap finished children.
    for (auto it = children.begin(); it != children.end();) {
      int status = 0;
      const pid_t rc = ::waitpid(it->pid, &status, WNOHANG);
      if (rc == 0) {
        ++it;
        continue;
      }
      const std::size_t i = it->run;
      const fs::path dir = run_dir(*mine[i]);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
      const int code = rc < 0              ? -1
                       : WIFEXITED(status) ? WEXITSTATUS(status)
                                           : 128 + WTERMSIG(status);
      if (code == 0 && fs::exists(dir / kDoneFile)) {
        state[i] = State::kDone;
        ++finished_now;
        resumed += it->resumed ? 1 : 0;
        seconds_sum += secs;
        ++seconds_n;
        if (!tty) say(progress_text() + "  (finished " + describe(i) + " in " + Clock(secs) + ")");
      } else if (code == kLockedExit) {
        state[i] = State::kHeld;
        held.push_back(i);
      } else if (stop != 0 && code > 128) {
        state[i] = State::kPending;  // stopped by our signal: resumable
      } else {
        state[i] = State::kFailed;
        ++failed;
        say("sweep: FAILED " + describe(i) + " with exit status " + std::to_string(code) + ": " +
            LastLine(dir / "train.log") + " (log: " + (dir / "train.log").string() + ")");
      }
      it = children.erase(it);
      if (tty) draw(true);
    }
    // Runs held by other processes: take them back when their lock goes.
    const auto now = std::chrono::steady_clock::now();
    if (!held.empty() && now - last_held_check > std::chrono::seconds(1)) {
      last_held_check = now;
      for (auto it = held.begin(); it != held.end();) {
        const fs::path dir = run_dir(*mine[*it]);
        if (fs::exists(dir / kDoneFile)) {
          state[*it] = State::kDone;
          it = held.erase(it);
        } else if (!LockHolder(dir)) {
          state[*it] = State::kPending;
          queue.push_back(*it);
          it = held.erase(it);
        } else {
          ++it;
        }
      }
    }
    if (children.empty() && (queue.empty() || stop != 0) && (held.empty() || stop != 0)) break;
    draw(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  draw(true);
  if (tty) std::cerr << '\n';

  const int stop = g_sweep_stop.load();
  const int done = count(State::kDone);
  std::cout << "sweep " << out << ": slice " << shard_name << " of " << sweep.runs.size()
            << " runs: " << done << "/" << mine.size() << " complete (" << done_before
            << " finished earlier, " << finished_now << " now, " << resumed << " of them resumed), "
            << failed << " failed" << (stop != 0 ? ", stopped by signal" : "") << '\n';
  if (stop != 0) {
    std::cerr << "sweep: stopped; run the same command again to resume\n";
    return 128 + stop;
  }
  return failed > 0 ? 1 : 0;
}

int RunSweepChild(const std::vector<std::string>& args) {
  // __sweep-run RUN_DIR SHARD -- train ARGS...
  if (args.size() < 4 || args[2] != "--" || args[3] != "train") {
    throw UsageError("__sweep-run is internal to spotter sweep");
  }
  // Die with the sweep: a SIGTERM (checkpoint, then exit) when the parent goes.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (const char* parent = std::getenv("SPOTTER_SWEEP_PARENT")) {
    if (std::to_string(::getppid()) != parent) return 128 + SIGTERM;
  }
  const fs::path dir = args[0];
  const std::string shard = args[1];
  const std::vector<std::string> train(args.begin() + 4, args.end());

  // The lock: an fcntl write lock, released by the kernel when this process ends however it ends.
  const int fd = ::open((dir / kLockFile).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw Error("cannot open '" + (dir / kLockFile).string() + "': " + std::strerror(errno));
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (::fcntl(fd, F_SETLK, &fl) != 0) {
    if (errno == EAGAIN || errno == EACCES) return kLockedExit;
    throw Error("cannot lock '" + (dir / kLockFile).string() + "': " + std::strerror(errno) +
                " (the sweep needs a file system with POSIX locks, e.g. NFS with lockd, Lustre "
                "mounted with -o flock)");
  }
  const std::string who = Host() + " " + std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, who.data(), who.size(), 0) < 0) {
    // The holder's name is for people reading the file; the lock itself is what counts.
  }

  auto mark_done = [&] {
    std::ifstream summary_file(dir / "summary.json");
    const json summary = json::parse(summary_file);
    json m;
    m["completed"] = Now();
    m["host"] = Host();
    m["shard"] = shard;
    for (const char* k : {"steps", "final_eval_return", "steps_to_threshold", "wall_seconds"}) {
      if (summary.contains(k)) m[k] = summary[k];
    }
    WriteFileAtomic(dir / kDoneFile, m.dump(2) + "\n");
  };
  if (fs::exists(dir / kDoneFile)) return 0;
  if (fs::exists(dir / "summary.json") && fs::exists(dir / "checkpoints" / "final")) {
    mark_done();  // finished, but stopped before its marker
    return 0;
  }
  std::vector<std::string> plugin_args;
  for (std::size_t k = 0; k + 1 < train.size(); ++k) {
    if (train[k] == "--plugin-path") {
      plugin_args.push_back(train[k]);
      plugin_args.push_back(train[k + 1]);
    }
  }
  const bool resume = HasCheckpoint(dir);
  {
    std::ofstream log(dir / "attempts.log", std::ios::app);
    log << (resume ? "resume " : "start ") << Now() << " host " << Host() << " pid " << ::getpid()
        << " shard " << shard << '\n';
  }
  int code = 0;
  if (resume) {
    std::vector<std::string> a = {"--resume", dir.string()};
    a.insert(a.end(), plugin_args.begin(), plugin_args.end());
    code = RunTrain(a);
  } else {
    // A fresh start: whatever a run killed before its first checkpoint left goes first.
    for (const char* f : {"checkpoints", "summary.json", "config.json", "episodes.csv", "eval.csv",
                          "updates.csv"}) {
      fs::remove_all(dir / f);
    }
    code = RunTrain(train);
  }
  if (code == 0 && fs::exists(dir / "summary.json")) mark_done();
  return code;
}

}  // namespace spotter::cli
