// Helpers for the MuJoCo-task env tests (header only): each test loads its env as the real
// plugin through the registry, and reads and writes it through the public interface only.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "spotter/env.h"
#include "spotter/error.h"
#include "spotter/registry.h"
#include "spotter/rng.h"
#include "spotter/space.h"

namespace spotter::env_test {

inline const Registry& TheRegistry(const char* file) {
  static const auto* registry = [file] {
    auto* r = new Registry();  // lives for the process: the envs point into it
    r->AddFile(file);
    return r;
  }();
  return *registry;
}

struct Q {
  Eigen::VectorXd pos, vel;
};

inline Q Get(const Env& env) {
  Q q;
  env.generalized_state()->GetState(q.pos, q.vel);
  return q;
}

inline void Set(Env& env, const Q& q) { env.generalized_state()->SetState(q.pos, q.vel); }

inline Eigen::VectorXd Vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

template <class E>
void ExpectThrowWith(const std::function<void()>& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no exception thrown";
  } catch (const E& e) {
    const std::string message = e.what();
    for (const auto& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "message '" << message << "' lacks '" << part << "'";
    }
  }
}

/// The signal's index, failing the test if it is missing.
inline std::size_t SignalIndex(const Env& env, const std::string& name) {
  const int i = env.FindSignal(name);
  EXPECT_GE(i, 0) << name;
  return static_cast<std::size_t>(i < 0 ? 0 : i);
}

/// Same seed and actions give the same trajectory; SaveState/LoadState continues bit for bit.
inline void ExpectDeterministicAndResumable(const std::function<PluginPtr<Env>()>& make) {
  auto a = make(), b = make();
  Eigen::VectorXd oa, ob, action;
  StepResult ra, rb;
  a->Reset(77, oa);
  b->Reset(77, ob);
  ASSERT_EQ(oa, ob);
  Rng rng(1);
  for (int t = 0; t < 300; ++t) {
    SampleInto(a->action_space(), rng, action);
    a->Step(action, ra);
    b->Step(action, rb);
    ASSERT_EQ(ra.observation, rb.observation) << t;
    ASSERT_EQ(ra.reward, rb.reward) << t;
    ASSERT_EQ(ra.terminated, rb.terminated) << t;
    if (ra.terminated || ra.truncated) {
      a->Reset(std::nullopt, oa);
      b->Reset(std::nullopt, ob);
      ASSERT_EQ(oa, ob);
    }
  }
  // Save mid-episode, load into a fresh instance, continue both.
  std::string saved, again, sa, sb;
  ASSERT_TRUE(a->SaveState(saved));
  auto c = make();
  c->Reset(3, ob);
  c->LoadState(saved);
  ASSERT_TRUE(c->SaveState(again));
  ASSERT_TRUE(again == saved);
  for (int t = 0; t < 200; ++t) {
    SampleInto(a->action_space(), rng, action);
    a->Step(action, ra);
    c->Step(action, rb);
    ASSERT_EQ(ra.observation, rb.observation) << t;
    ASSERT_EQ(ra.reward, rb.reward) << t;
    if (ra.terminated || ra.truncated) {
      a->Reset(std::nullopt, oa);
      c->Reset(std::nullopt, ob);
      ASSERT_EQ(oa, ob);
    }
  }
  a->SaveState(sa);
  c->SaveState(sb);
  EXPECT_TRUE(sa == sb);
  EXPECT_THROW(c->LoadState("garbage"), Error);
}

/// A written generalized state reads back (angles to rounding), whatever it was.
inline void ExpectRoundTrip(Env& env, const Q& q, double tol = 1e-12) {
  Set(env, q);
  const Q r = Get(env);
  ASSERT_EQ(r.pos.size(), q.pos.size());
  for (Eigen::Index i = 0; i < q.pos.size(); ++i) {
    EXPECT_NEAR(r.pos[i], q.pos[i], tol) << "qpos[" << i << "]";
    EXPECT_NEAR(r.vel[i], q.vel[i], tol) << "qvel[" << i << "]";
  }
}

}  // namespace spotter::env_test
