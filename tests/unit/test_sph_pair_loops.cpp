// The vectorised inner loops of the SPH density and force computations (src/sph/pair_loops.hpp,
// private) against plain scalar sums of their definitions: every kernel, list lengths that are and
// are not whole vectors, sentinel padding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pair_loops.hpp"

namespace sph = multizoom::sph;

TEST(SphPairLoops, DensitySumsMatchScalarSumsForEveryKernel) {
  // Tolerance 1e-13 relative: the vector loop sums in eight lanes, so only the order of the
  // additions differs (about 50 terms of one sign, rounding ~1e-16 each).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const double H = 1.3;
  for (auto k :
       {sph::KernelType::CubicSpline, sph::KernelType::WendlandC2, sph::KernelType::WendlandC4})
    for (std::size_t n = 0; n <= 41; ++n) {
      std::vector<double> r2(n + sph::kPairPad), m(n + sph::kPairPad);
      double w = 0, dwq = 0, mw = 0;
      std::size_t count = 0;
      for (std::size_t j = 0; j < n; ++j) {
        const double r = 1.5 * H * u(rng);
        r2[j] = j == 3 ? H * H : r * r;  // one entry exactly at the support: outside
        m[j] = 0.5 + u(rng);
        if (r2[j] < H * H) {
          const double q = std::sqrt(r2[j]) / H;
          w += sph::kernel_w(k, q);
          dwq += -sph::kernel_dw(k, q) * q;
          mw += m[j] * sph::kernel_w(k, q);
          ++count;
        }
      }
      // The sentinel padding of a pair list adds nothing.
      const std::size_t np = (n + sph::kPairPad - 1) / sph::kPairPad * sph::kPairPad;
      for (std::size_t j = n; j < np; ++j) r2[j] = sph::kSentinelR2, m[j] = 0.0;
      for (std::size_t len : {n, np}) {
        const sph::KernelSums s = sph::density_sums(k, r2.data(), m.data(), len, H);
        EXPECT_NEAR(s.w, w, 1e-13 * std::abs(w)) << n;
        EXPECT_NEAR(s.dwq, dwq, 1e-13 * std::abs(dwq)) << n;
        EXPECT_NEAR(s.mw, mw, 1e-13 * std::abs(mw)) << n;
        EXPECT_EQ(s.count, count) << n;
      }
    }
}

TEST(SphPairLoops, PairListAndSelectionMatchTheirDefinitions) {
  // select_within returns, in order, every point within R and none beyond R (1 + 1e-4) (its
  // single-precision slack); pair_list gives r^2 to rounding (1e-15 relative) and the masses
  // exactly, then sentinels to a whole vector.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t n : {0u, 1u, 15u, 16u, 17u, 100u}) {
    std::vector<double> x(n), y(n), z(n), m(n);
    std::vector<float> fx(n), fy(n), fz(n);
    for (std::size_t j = 0; j < n; ++j) {
      x[j] = u(rng), y[j] = u(rng), z[j] = u(rng), m[j] = 1 + u(rng);
      fx[j] = static_cast<float>(x[j]), fy[j] = static_cast<float>(y[j]);
      fz[j] = static_cast<float>(z[j]);
    }
    const double xa = 0.1, ya = -0.2, za = 0.05, R = 0.7;
    std::vector<std::uint32_t> sel(n + sph::kSelectPad);
    const std::size_t ns =
        sph::select_within(fx.data(), fy.data(), fz.data(), nullptr, n, 0.1f, -0.2f, 0.05f, 0.0f,
                           static_cast<float>(R), sel.data());
    std::size_t k = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double d2 =
          (x[j] - xa) * (x[j] - xa) + (y[j] - ya) * (y[j] - ya) + (z[j] - za) * (z[j] - za);
      if (k < ns && sel[k] == j) {
        EXPECT_LT(d2, R * R * (1 + 1e-4) * (1 + 1e-6)) << j;
        ++k;
      } else {
        EXPECT_GE(d2, R * R * (1 - 1e-6)) << j;  // missed only if outside (float rounding)
      }
    }
    EXPECT_EQ(k, ns);
    std::vector<double> r2(ns + sph::kPairPad), lm(ns + sph::kPairPad);
    std::vector<sph::PosMass> pm(std::max<std::size_t>(n, 1));
    sph::pack_positions(x.data(), y.data(), z.data(), m.data(), n, pm.data());
    const std::vector<std::uint32_t> selected(sel.begin(), sel.begin() + ns);
    const std::size_t np =
        sph::pair_list(pm.data(), sel.data(), ns, xa, ya, za, r2.data(), lm.data());
    EXPECT_EQ(np % sph::kPairPad, 0u);
    EXPECT_LT(np, ns + sph::kPairPad);
    for (std::size_t i = 0; i < ns; ++i) {
      const std::uint32_t j = selected[i];
      const double d2 =
          (x[j] - xa) * (x[j] - xa) + (y[j] - ya) * (y[j] - ya) + (z[j] - za) * (z[j] - za);
      EXPECT_NEAR(r2[i], d2, 1e-15 * d2 + 1e-300);
      EXPECT_EQ(lm[i], m[j]);
    }
    for (std::size_t i = ns; i < np; ++i) {
      EXPECT_EQ(r2[i], sph::kSentinelR2);
      EXPECT_EQ(lm[i], 0.0);
    }
  }
}
