// basin/core/rng.hpp — the only source of randomness in basin.
//
// Every random choice flows from an explicit seed: an Rng is constructed from one and
// never from the clock. The generator is std::mt19937_64, whose output sequence the C++
// standard fixes; the distributions below are written here (not std::*_distribution,
// whose algorithms differ between standard libraries), so the same seed gives the same
// numbers, bit for bit, on every platform.
//
// Independent streams (one per candidate, per thread, per trial) come from `split(k)`,
// which derives a child seed from the parent seed and k by SplitMix64; a child does not
// depend on how many numbers the parent has drawn.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace basin {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : seed_(seed), engine_(seed) {}

  std::uint64_t seed() const { return seed_; }

  /// A child generator for stream k: a pure function of (seed, k).
  Rng split(std::uint64_t k) const;

  /// Raw 64 random bits.
  std::uint64_t bits() { return engine_(); }
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0, without modulo bias.
  std::uint64_t index(std::uint64_t n);
  /// Standard normal (Marsaglia's polar method).
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// Vector of independent standard normals.
  template <int N>
  Eigen::Matrix<double, N, 1> normal_vector(int n = N) {
    Eigen::Matrix<double, N, 1> v(n);
    for (int i = 0; i < n; ++i) v[i] = normal();
    return v;
  }
  /// A uniform direction on S²: three standard normals, normalised (drawn again in the
  /// never-seen case of a vector too short to normalise).
  Eigen::Vector3d unit_vector() {
    Eigen::Vector3d v;
    double n2;
    do {
      v = normal_vector<3>();
      n2 = v.squaredNorm();
    } while (n2 < 1e-300);
    return v / std::sqrt(n2);
  }

 private:
  std::uint64_t seed_;
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// SplitMix64 finaliser: a well-mixed 64-bit hash, used to derive seeds.
std::uint64_t splitmix64(std::uint64_t x);

}  // namespace basin
