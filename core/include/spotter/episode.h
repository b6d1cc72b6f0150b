// The bookkeeping every env repeats: the step count toward the time limit, whether the episode
// has ended, the contract errors of Step() outside an episode, and their part of a saved state.
#pragma once

#include <string>

#include "spotter/error.h"
#include "spotter/state_io.h"

namespace spotter {

class EpisodeClock {
 public:
  /// An episode is truncated after `max_steps` steps (Gymnasium's max_episode_steps).
  explicit EpisodeClock(int max_steps) : max_steps_(max_steps) {}

  int max_steps() const { return max_steps_; }
  int steps() const { return steps_; }

  /// A new episode begins (Reset()).
  void Start() {
    steps_ = 0;
    ended_ = false;
    started_ = true;
  }
  /// @throws ContractError naming `who` unless an episode is running.
  void RequireRunning(const std::string& who) const {
    if (!ended_) return;
    throw ContractError(who + (started_ ? ": Step() called after the episode ended; call Reset() "
                                          "first"
                                        : ": Step() called before the first Reset(); call Reset() "
                                          "first"));
  }
  /// Counts one step and returns whether it truncates the episode; the episode ends when the
  /// step terminated it or truncated it.
  bool Tick(bool terminated) {
    ++steps_;
    const bool truncated = steps_ >= max_steps_;
    ended_ = terminated || truncated;
    return truncated;
  }

  void Write(StateWriter& w) const {
    w.Put(steps_);
    w.Put(ended_);
    w.Put(started_);
  }
  /// Reads what Write() wrote into a copy (apply it once the whole state has been read).
  EpisodeClock Read(StateReader& r) const {
    EpisodeClock c(max_steps_);
    c.steps_ = r.Get<int>();
    c.ended_ = r.Get<bool>();
    c.started_ = r.Get<bool>();
    return c;
  }

 private:
  int max_steps_;
  int steps_ = 0;
  bool ended_ = true;  ///< Before the first Start() and after a terminated or truncated step.
  bool started_ = false;
};

}  // namespace spotter
