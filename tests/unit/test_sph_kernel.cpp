// SPH kernels (src/sph/kernel.hpp) against their defining properties: unit normalisation, compact
// support, the derivative of the closed form, smoothness at the joins, and known central values.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "multizoom/sph/kernel.hpp"

namespace sph = multizoom::sph;

namespace {

constexpr sph::KernelType kAll[] = {sph::KernelType::CubicSpline, sph::KernelType::WendlandC2,
                                    sph::KernelType::WendlandC4};

// Integral of 4 pi r^2 W(r, H) over [0, H] by composite Simpson with n intervals.
double mass(sph::KernelType t, double H, int n) {
  const double dr = H / n;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = i * dr;
    const double f = 4.0 * std::numbers::pi * r * r * sph::kernel_W(t, r, H);
    s += f * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
  }
  return s * dr / 3.0;
}

}  // namespace

TEST(SphKernel, NormalisedToOne) {
  // Simpson's rule on piecewise polynomials of degree <= 9 with 2000 intervals (the M4 join at
  // q = 1/2 falls on a node): error far below 1e-10.
  for (auto t : kAll)
    for (double H : {0.3, 1.0, 2.5})
      EXPECT_NEAR(mass(t, H, 2000), 1.0, 1e-10) << sph::kernel_name(t);
}

TEST(SphKernel, CompactSupportAndPositive) {
  for (auto t : kAll) {
    EXPECT_EQ(sph::kernel_W(t, 1.0, 1.0), 0.0);
    EXPECT_EQ(sph::kernel_W(t, 1.7, 1.0), 0.0);
    EXPECT_EQ(sph::kernel_dWdr(t, 1.2, 1.0), 0.0);
    double prev = sph::kernel_W(t, 0.0, 1.0);
    for (int i = 1; i < 1000; ++i) {  // positive and decreasing inside the support
      const double w = sph::kernel_W(t, i * 1e-3, 1.0);
      EXPECT_GT(w, 0.0);
      EXPECT_LT(w, prev);
      prev = w;
    }
  }
}

TEST(SphKernel, DerivativeMatchesFiniteDifference) {
  // Central differences with step 1e-6 H: truncation ~1e-12 times the third derivative, rounding
  // ~1e-10 relative; tolerance 1e-6 of the kernel's scale sigma / H^4.
  for (auto t : kAll) {
    const double H = 0.7;
    const double scale = sph::kernel_sigma(t) / std::pow(H, 4);
    for (double q : {0.05, 0.2, 0.37, 0.49, 0.51, 0.63, 0.8, 0.95}) {
      const double r = q * H, h = 1e-6 * H;
      const double fd = (sph::kernel_W(t, r + h, H) - sph::kernel_W(t, r - h, H)) / (2 * h);
      EXPECT_NEAR(sph::kernel_dWdr(t, r, H), fd, 1e-6 * scale) << sph::kernel_name(t) << " q " << q;
    }
  }
}

TEST(SphKernel, SmoothAtJoinsAndEdge) {
  // The M4 pieces meet with equal value and slope at q = 1/2; every kernel and its slope vanish at
  // q = 1 (continuous with the outside).
  const auto t = sph::KernelType::CubicSpline;
  EXPECT_NEAR(sph::kernel_w(t, 0.5 - 1e-12), sph::kernel_w(t, 0.5 + 1e-12), 1e-10);
  EXPECT_NEAR(sph::kernel_dw(t, 0.5 - 1e-12), sph::kernel_dw(t, 0.5 + 1e-12), 1e-10);
  EXPECT_NEAR(sph::kernel_w(t, 0.5), 0.25, 1e-15);  // 1 - 6/4 + 6/8
  for (auto k : kAll) {
    EXPECT_NEAR(sph::kernel_w(k, 1.0 - 1e-9), 0.0, 1e-15);
    EXPECT_NEAR(sph::kernel_dw(k, 1.0 - 1e-9), 0.0, 1e-12);
    EXPECT_EQ(sph::kernel_dw(k, 0.0), 0.0);  // smooth at the centre
  }
}

TEST(SphKernel, CentralValues) {
  // W(0, H) = sigma / H^3 with w(0) = 1 for all three.
  EXPECT_DOUBLE_EQ(sph::kernel_W(sph::KernelType::CubicSpline, 0.0, 2.0),
                   8.0 / std::numbers::pi / 8.0);
  EXPECT_DOUBLE_EQ(sph::kernel_W(sph::KernelType::WendlandC2, 0.0, 1.0),
                   21.0 / (2 * std::numbers::pi));
  EXPECT_DOUBLE_EQ(sph::kernel_W(sph::KernelType::WendlandC4, 0.0, 1.0),
                   495.0 / (32 * std::numbers::pi));
}

TEST(SphKernel, Names) {
  for (auto t : kAll) {
    sph::KernelType back;
    ASSERT_TRUE(sph::parse_kernel(sph::kernel_name(t), back));
    EXPECT_EQ(back, t);
  }
  sph::KernelType x;
  EXPECT_FALSE(sph::parse_kernel("gaussian", x));
}
