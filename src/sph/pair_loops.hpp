#pragma once
// Private: the inner loops of the SPH density and force computations over a contiguous list of
// candidate neighbours, written branch-free so that they vectorise: explicit AVX-512 for the force
// loop where the build targets it, `omp simd` otherwise (pair_loops.cpp is compiled with -O3 and
// reassociation allowed; see CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "multizoom/sph/forces.hpp"
#include "multizoom/sph/kernel.hpp"

namespace multizoom::sph {

// sum_j w(q_j), sum_j (-w'(q_j)) q_j, sum_j m_j w(q_j) and the count of q_j < 1, q = sqrt(r2) / H.
struct KernelSums {
  double w = 0, dwq = 0, mw = 0;
  std::size_t count = 0;
};
KernelSums density_sums(KernelType k, const double* r2, const double* m, std::size_t n, double H);

// The per-particle state the force loop reads of a neighbour, one cache line per particle (tree
// order): the pair loop loads all of a candidate's fields from one line.
struct alignas(64) ForceState {
  double H, vx, vy, vz, pr, c, rho, fb;
};

// A candidate's position relative to the group centre and its mass, one 32-byte record (the pair
// loop loads eight whole and transposes them, as it does the states).
struct alignas(32) PosMass {
  double x, y, z, m;
};

// The candidates of a force group: positions and masses by candidate (the gather's list), and each
// candidate's ForceState, s[idx[k]].
struct ForceCandidates {
  const PosMass* pm;
  const std::uint32_t* idx;
  const ForceState* s;
  std::size_t n;  // length of the selection
};

// One target: its position relative to the group centre and its state.
struct ForceTarget {
  double x, y, z;
  ForceState s;
};

// Accumulated pair terms of one target.
struct ForceSums {
  double ax = 0, ay = 0, az = 0, du = 0, vsig = 0;
};

// Pressure, viscosity, du/dt and signal velocity of target a against the candidates sel[0..b.n)
// of b, counting those with 0 < r_ab < (H_a + H_b) / 2 (forces.hpp has the equations).
ForceSums force_sums(const ForceParams& prm, const ForceTarget& a, const ForceCandidates& b,
                     const std::uint32_t* sel);

// Slack of the single-precision selection: R^2 is enlarged by this relative amount, far above
// the rounding of group-relative coordinates (~1e-6 relative at the edge of the search), so that
// the selection is a superset of the exact one. The callers' double-precision loops apply the exact
// test again: results do not depend on the slack.
inline constexpr float kSelectSlack = 1e-4f;
// Pair lists are padded to a multiple of this with a sentinel entry (a massless point at
// kSentinelDistance, or r^2 = kSentinelR2) that never interacts: the vectorised loops then run
// whole vectors (8 doubles with AVX-512) and no scalar remainder.
inline constexpr std::size_t kPairPad = 8;
inline constexpr double kSentinelDistance = 1e30;
inline constexpr double kSentinelR2 = 1e300;

// Pads sel[0..n) with `sentinel` up to a multiple of kPairPad; returns the new length (sel must
// hold n + kPairPad - 1 entries).
inline std::size_t pad_selection(std::uint32_t* sel, std::size_t n, std::uint32_t sentinel) {
  while (n % kPairPad != 0) sel[n++] = sentinel;
  return n;
}

// The density loop's pair list of a target at (xa, ya, za): r2[k] = |x_sel[k] - xa|^2 and
// m[k] = m_sel[k] for k < n, then sentinel entries (r2 = kSentinelR2, m = 0) up to the returned
// length, the next multiple of kPairPad (r2 and m must hold n + kPairPad - 1 entries). sel must
// hold n + kPairPad - 1 entries: its tail is padded with index 0 (pm must then hold one record).
std::size_t pair_list(const PosMass* pm, std::uint32_t* sel, std::size_t n, double xa, double ya,
                      double za, double* r2, double* m);

// pm[k] = {x[k], y[k], z[k], m[k]} for k < n.
inline void pack_positions(const double* x, const double* y, const double* z, const double* m,
                           std::size_t n, PosMass* pm) {
  for (std::size_t k = 0; k < n; ++k) pm[k] = {x[k], y[k], z[k], m[k]};
}

// Entries past the count that select_within may write (whole-vector stores).
inline constexpr std::size_t kSelectPad = 16;

// Selection in single precision: writes to `out` the indices k of the n points (x, y, z) with
// (x_k - xa)^2 + ... < R^2 (1 + kSelectSlack) and returns their count; with H given,
// R = (Ha + H_k) / 2 per point. `out` must hold n + kSelectPad entries. Uses AVX-512 compression
// where the build targets it, a branch-free scalar loop otherwise (same result).
std::size_t select_within(const float* x, const float* y, const float* z, const float* H,
                          std::size_t n, float xa, float ya, float za, float Ha, float R,
                          std::uint32_t* out);

}  // namespace multizoom::sph
