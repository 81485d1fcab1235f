#pragma once
/// Reproducible random numbers for initial conditions: the standard's mt19937_64 engine (whose
/// output sequence the C++ standard fixes) with our own conversion to doubles, so that a seed gives
/// the same ICs with any compiler and standard library.
#include <cstdint>
#include <random>

namespace multizoom::ics {

/// Seeded generator of uniform doubles.
class Random {
 public:
  /// Generator for a given seed.
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// Uniform double in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform double in (0, 1) (never 0, for logarithms and inverse powers).
  double uniform_open();

 private:
  std::mt19937_64 engine_;
};

}  // namespace multizoom::ics
