#pragma once
/// A counter-based random generator (SplitMix64, Steele, Lea & Flood 2014): the numbers depend
/// only on the key, never on the order in which particles or threads draw them, so that stochastic
/// physics gives the same result for any thread count and after a restart. Key a stream by
/// (particle ID, step, purpose) with keyed(); the zoom's splitting keys it by (seed, ID, step).
/// The initial-condition generators keep their sequential Mersenne Twister (ics::Random).
#include <cmath>
#include <cstdint>
#include <numbers>

namespace multizoom {

/// What a keyed stream is for: different purposes of the same particle and step never share
/// numbers. New stochastic modules add a value here.
enum class RandomPurpose : std::uint64_t {
  Split = 1,          ///< zoom splitting (rotations, velocity dispersion)
  StarFormation = 2,  ///< conversion of gas into stars
  Feedback = 3,       ///< directions of kinetic feedback
  Test = 99,          ///< unit tests
};

/// SplitMix64 stream keyed by (seed, stream).
class CounterRandom {
 public:
  /// Starts the stream `stream` of `seed`.
  CounterRandom(std::uint64_t seed, std::uint64_t stream)
      : s_(seed * 0x9E3779B97F4A7C15ull ^
           (stream + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull) {}
  /// The stream of particle `id` at `step` for `purpose` (run seed `seed`).
  static CounterRandom keyed(std::uint64_t seed, std::uint64_t id, std::uint64_t step,
                             RandomPurpose purpose) {
    std::uint64_t k = mix(id + 0x9E3779B97F4A7C15ull);
    k = mix(k ^ (step + 0xD1B54A32D192ED03ull));
    k = mix(k ^ static_cast<std::uint64_t>(purpose));
    return CounterRandom(seed, k);
  }
  /// The SplitMix64 finaliser (a bijection of 64-bit words with full avalanche).
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Next 64 random bits.
  std::uint64_t bits() { return mix(s_ += 0x9E3779B97F4A7C15ull); }
  /// Uniform in [0, 1) (53 bits).
  double uniform() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }
  /// Standard normal (Box-Muller).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t s_;
};

}  // namespace multizoom
