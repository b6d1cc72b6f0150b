// A small, portable random number generator (xoshiro256** seeded through SplitMix64).
//
// The standard library's distributions differ between implementations; these do not, so the
// same seed gives the same numbers with any compiler. Everything random in Spotter (env resets,
// space sampling, agents) draws from an Rng.
#pragma once

#include <cmath>
#include <cstdint>

namespace spotter {

/// SplitMix64 step: mixes `state` forward and returns the next output.
inline std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Derives an independent seed for sub-stream `stream` of `seed` (envs, agents, evaluation).
inline std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t s = seed ^ (0xD1B54A32D192ED03ULL * (stream + 1));
  SplitMix64(s);
  return SplitMix64(s);
}

/// xoshiro256** generator with portable distributions.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { Seed(seed); }

  /// Restarts the stream from `seed`.
  void Seed(std::uint64_t seed) {
    std::uint64_t sm = seed;
    for (auto& word : s_) word = SplitMix64(sm);
    has_spare_normal_ = false;
  }

  /// Next raw 64-bit value.
  std::uint64_t Next() {
    const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1), 53 random bits.
  double Uniform01() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

  /// Uniform in [low, high).
  double Uniform(double low, double high) { return low + (high - low) * Uniform01(); }

  /// Uniform integer in [0, n), without modulo bias. `n` must be positive.
  std::uint64_t UniformInt(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t x = Next();
    while (x >= limit) x = Next();
    return x % n;
  }

  /// Standard normal (Marsaglia's polar method).
  double Normal() {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return spare_normal_;
    }
    double u = 0, v = 0, s = 0;
    do {
      u = 2.0 * Uniform01() - 1.0;
      v = 2.0 * Uniform01() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    spare_normal_ = v * factor;
    has_spare_normal_ = true;
    return u * factor;
  }

  /// Normal with mean `mean` and standard deviation `stddev`.
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  /// The whole generator state, for checkpoints.
  struct State {
    std::uint64_t s[4];
    double spare_normal;
    bool has_spare_normal;
  };
  State state() const {
    return State{{s_[0], s_[1], s_[2], s_[3]}, spare_normal_, has_spare_normal_};
  }
  void set_state(const State& st) {
    for (int i = 0; i < 4; ++i) s_[i] = st.s[i];
    spare_normal_ = st.spare_normal;
    has_spare_normal_ = st.has_spare_normal;
  }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace spotter
