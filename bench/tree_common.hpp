#pragma once
// Shared by the tree benchmarks (bench_tree, accuracy_table, gadget_box_compare, tree_memory):
// reproducible particle sets, the reference-data paths, error statistics and timing helpers.
//
// Particle sets (all with a fixed seed, so every program sees the same particles):
//  - hernquist(N): isolated Hernquist sphere, G = M = a = 1, r = a sqrt(X) / (1 - sqrt(X)) with X
//    uniform on [0, (100/101)^2] (truncated at 100 a), isotropic directions, equal masses 1/N.
//    Softening eps = 0.01 a (kHernquistEps).
//  - clustered_box(N): a clustered periodic unit box (L = 1, total mass 1): 25 % of the particles
//    uniform, 75 % in 400 clumps with a fixed catalogue (independent of N: the same density field
//    sampled more finely as N grows). Clump masses dn/dm ~ m^-1.9 over three decades, Hernquist
//    profiles (an NFW-like 1/r cusp) of scale r_s = 0.02 (m / m_max)^(1/3) truncated at 10 r_s,
//    centres uniform; positions wrapped into [0, 1). Softening eps = 1e-3 (kBoxEps).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/ics/random.hpp"

namespace bench {

inline constexpr double kHernquistEps = 0.01;
inline constexpr double kBoxEps = 1e-3;

inline void isotropic(multizoom::ics::Random& rng, double r, double& x, double& y, double& z) {
  const double cz = 2.0 * rng.uniform() - 1.0;
  const double ph = 2.0 * std::numbers::pi * rng.uniform();
  const double sz = std::sqrt(std::max(0.0, 1.0 - cz * cz));
  x = r * sz * std::cos(ph);
  y = r * sz * std::sin(ph);
  z = r * cz;
}

// Radius of a Hernquist profile of scale a truncated at c a: M(<r) / M(<c a) = X.
inline double hernquist_radius(multizoom::ics::Random& rng, double a, double c) {
  const double xmax = (c / (1.0 + c)) * (c / (1.0 + c));
  const double s = std::sqrt(rng.uniform() * xmax);
  return a * s / (1.0 - s);
}

inline multizoom::Particles hernquist(std::size_t n, std::uint64_t seed = 20240611) {
  multizoom::ics::Random rng(seed);
  multizoom::Particles p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    isotropic(rng, hernquist_radius(rng, 1.0, 100.0), p.x[i], p.y[i], p.z[i]);
    p.mass[i] = 1.0 / static_cast<double>(n);
    p.id[i] = i + 1;
    p.type[i] = 1;
  }
  return p;
}

inline multizoom::Particles clustered_box(std::size_t n, std::uint64_t seed = 777) {
  // Fixed clump catalogue (its own seed), then N particles.
  constexpr int kClumps = 400;
  constexpr double kBackground = 0.25;
  multizoom::ics::Random cat(4242);
  std::vector<double> cx(kClumps), cy(kClumps), cz(kClumps), rs(kClumps), cum(kClumps);
  double mmax = 0, total = 0;
  std::vector<double> m(kClumps);
  for (int k = 0; k < kClumps; ++k) {
    // dn/dm ~ m^-1.9 on [1, 1000]: inverse CDF of m^-0.9.
    const double lo = 1.0, hi = 1000.0, e = -0.9;
    const double u = cat.uniform();
    m[k] = std::pow(std::pow(lo, e) + u * (std::pow(hi, e) - std::pow(lo, e)), 1.0 / e);
    cx[k] = cat.uniform();
    cy[k] = cat.uniform();
    cz[k] = cat.uniform();
    mmax = std::max(mmax, m[k]);
  }
  for (int k = 0; k < kClumps; ++k) {
    rs[k] = 0.02 * std::cbrt(m[k] / mmax);
    total += m[k];
    cum[k] = total;
  }
  multizoom::ics::Random rng(seed);
  multizoom::Particles p;
  p.resize(n);
  auto wrap = [](double v) {
    v -= std::floor(v);
    return v >= 1.0 ? 0.0 : v;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (rng.uniform() < kBackground) {
      p.x[i] = rng.uniform();
      p.y[i] = rng.uniform();
      p.z[i] = rng.uniform();
    } else {
      const double u = rng.uniform() * total;
      const int k = static_cast<int>(std::upper_bound(cum.begin(), cum.end(), u) - cum.begin());
      const int kk = std::min(k, kClumps - 1);
      double dx, dy, dz;
      isotropic(rng, hernquist_radius(rng, rs[kk], 10.0), dx, dy, dz);
      p.x[i] = wrap(cx[kk] + dx);
      p.y[i] = wrap(cy[kk] + dy);
      p.z[i] = wrap(cz[kk] + dz);
    }
    p.mass[i] = 1.0 / static_cast<double>(n);
    p.id[i] = i + 1;
    p.type[i] = 1;
  }
  return p;
}

// Reference data: $MULTIZOOM_DATA, else tests/data of the repository, else the shared/data folder
// beside the repository (MULTIZOOM_BENCH_DATA, set by bench/CMakeLists.txt).
inline std::filesystem::path data_file(const std::string& rel) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* d = std::getenv("MULTIZOOM_DATA"); d && *d) dirs.emplace_back(d);
#ifdef MULTIZOOM_BENCH_REPO
  dirs.emplace_back(fs::path(MULTIZOOM_BENCH_REPO) / "tests" / "data");
#endif
#ifdef MULTIZOOM_BENCH_DATA
  dirs.emplace_back(MULTIZOOM_BENCH_DATA);
#endif
  for (const auto& d : dirs)
    if (fs::exists(d / rel)) return d / rel;
  return {};
}

// Quantile q in [0, 1] of the values (sorted copy; linear interpolation between order statistics).
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

inline double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? NAN : std::sqrt(s / static_cast<double>(v.size()));
}

// `count` distinct indices out of [0, n), reproducible.
inline std::vector<std::size_t> random_subset(std::size_t n, std::size_t count,
                                              std::uint64_t seed) {
  multizoom::ics::Random rng(seed);
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  count = std::min(count, n);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng.uniform() * static_cast<double>(n - i));
    std::swap(idx[i], idx[std::min(j, n - 1)]);
  }
  idx.resize(count);
  std::sort(idx.begin(), idx.end());
  return idx;
}

}  // namespace bench
