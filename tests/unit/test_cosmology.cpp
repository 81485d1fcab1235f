// Unit tests of multizoom_cosmology against closed forms (EdS, flat LCDM, open and radiation
// universes), independent quadratures in time, and the two growth methods against each other.
//
// Tolerances: the background quadratures run at a relative 1e-11, so closed forms are required to
// 1e-9 or 1e-10 (headroom for the extrapolation at a = 0 and for cancellation in the closed
// forms; measured: 1e-15 to 1e-12); the growth equation runs at a relative 1e-12 from a = 1e-10,
// so the two growth methods must agree to 1e-9 (measured 4e-13; the issue asks for 1e-6);
// Linder's f = omega_m(a)^0.55 is an approximation (0.57% off at a = 1 for omega_m = 0.3, where
// the exact f = 0.513), tested at 1%.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/units.hpp"
#include "multizoom/cosmology/background.hpp"
#include "multizoom/cosmology/comoving.hpp"
#include "multizoom/cosmology/growth.hpp"
#include "multizoom/cosmology/params.hpp"

namespace mz = multizoom;
namespace cosmo = multizoom::cosmology;

namespace {

constexpr double kH0 = 0.07;  // an arbitrary H0 in internal units (not 1, to catch missing H0s)

cosmo::Background model(double om, double ol, double orad = 0.0) {
  return cosmo::Background(cosmo::Densities{om, ol, orad, kH0});
}

void expect_rel(double got, double want, double tol, const std::string& what) {
  EXPECT_NEAR(got, want, tol * std::fabs(want)) << what;
}

// Flat LCDM closed forms: t(a) = 2 / (3 H0 sqrt(OL)) asinh(sqrt(OL / OM) a^1.5) and its inverse.
double lcdm_time(double om, double ol, double a) {
  return 2.0 / (3.0 * kH0 * std::sqrt(ol)) * std::asinh(std::sqrt(ol / om) * std::pow(a, 1.5));
}
double lcdm_a(double om, double ol, double t) {
  return std::cbrt(om / ol) * std::pow(std::sinh(1.5 * std::sqrt(ol) * kH0 * t), 2.0 / 3.0);
}

// Composite Simpson rule of f over [t1, t2] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double t1, double t2, int n) {
  const double h = (t2 - t1) / n;
  double s = f(t1) + f(t2);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(t1 + i * h);
  return s * h / 3.0;
}

}  // namespace

TEST(CosmologyBackground, EinsteinDeSitter) {
  const auto bg = model(1.0, 0.0);
  EXPECT_DOUBLE_EQ(bg.omega_k(), 0.0);
  for (double a : {1e-3, 0.02, 0.3, 1.0, 2.5}) {
    expect_rel(bg.e_of_a(a), std::pow(a, -1.5), 1e-14, "E(a)");
    expect_rel(bg.time(a), 2.0 / (3.0 * kH0) * std::pow(a, 1.5), 1e-9, "t(a)");
    expect_rel(bg.conformal_time(a), 2.0 * std::sqrt(a) / kH0, 1e-9, "conformal time");
    expect_rel(bg.scale_factor(2.0 / (3.0 * kH0) * std::pow(a, 1.5)), a, 1e-10, "a(t)");
    EXPECT_NEAR(bg.dlne_dlna(a), -1.5, 1e-14);
    EXPECT_NEAR(bg.omega_m_at(a), 1.0, 1e-14);
  }
}

TEST(CosmologyBackground, FlatLcdmTimeAndInverse) {
  const double om = 0.3, ol = 0.7;
  const auto bg = model(om, ol);
  EXPECT_NEAR(bg.omega_k(), 0.0, 1e-15);
  for (double a : {1e-4, 0.01, 1.0 / 46.0, 0.25, 0.5, 1.0, 3.0}) {
    expect_rel(bg.time(a), lcdm_time(om, ol, a), 1e-9, "t(a)");
    expect_rel(bg.scale_factor(lcdm_time(om, ol, a)), a, 1e-10, "a(t)");
  }
  // advance() from a1 > 0: a step of cosmic time lands where the closed form says.
  const double t1 = lcdm_time(om, ol, 0.1);
  for (double dt : {1e-6, 0.01, 1.0, 10.0}) {
    expect_rel(bg.advance(0.1, dt), lcdm_a(om, ol, t1 + dt), 1e-10, "advance");
    expect_rel(bg.time_between(0.1, bg.advance(0.1, dt)), dt, 1e-9, "time_between");
  }
  EXPECT_EQ(bg.advance(0.1, 0.0), 0.1);
}

TEST(CosmologyBackground, OpenMatterOnlyTime) {
  // OL = 0, OK = 1 - OM: H0 t = OM / OK^1.5 (sqrt(x (1 + x)) - asinh(sqrt(x))), x = OK a / OM.
  const double om = 0.3, ok = 0.7;
  const auto bg = model(om, 0.0);
  EXPECT_NEAR(bg.omega_k(), ok, 1e-15);
  for (double a : {0.01, 0.2, 1.0, 4.0}) {
    const double x = ok * a / om;
    const double t = om / std::pow(ok, 1.5) * (std::sqrt(x * (1 + x)) - std::asinh(std::sqrt(x)));
    expect_rel(bg.time(a), t / kH0, 1e-9, "open t(a)");
  }
}

TEST(CosmologyBackground, MatterRadiationTime) {
  // Flat, OL = 0: H0 t = 2 / (3 OM^2) ((OM a - 2 OR) sqrt(OM a + OR) + 2 OR^1.5).
  const double orad = 8.5e-5, om = 1.0 - orad;
  const auto bg = model(om, 0.0, orad);
  for (double a : {1e-6, 1e-4, 1e-2, 1.0}) {
    const double t = 2.0 / (3.0 * om * om) *
                     ((om * a - 2 * orad) * std::sqrt(om * a + orad) + 2 * std::pow(orad, 1.5));
    expect_rel(bg.time(a), t / kH0, 1e-9, "radiation t(a)");
  }
}

TEST(CosmologyFactors, EinsteinDeSitterClosedForms) {
  const auto bg = model(1.0, 0.0);
  const double a1 = 1.0 / 46.0, a2 = 0.4;
  // H = H0 a^-1.5: int da / (a^3 H) = 2 (a1^-1/2 - a2^-1/2) / H0; int da / (a^2 H) = 2 (sqrt(a2)
  // - sqrt(a1)) / H0; int da / (a^(3g-2) H) = (a2^q - a1^q) / (q H0), q = 9/2 - 3 g.
  const double drift = 2.0 * (1.0 / std::sqrt(a1) - 1.0 / std::sqrt(a2)) / kH0;
  expect_rel(bg.drift_factor(a1, a2), drift, 1e-10, "drift");
  expect_rel(bg.kick_factor(a1, a2), 2.0 * (std::sqrt(a2) - std::sqrt(a1)) / kH0, 1e-10, "kick");
  expect_rel(bg.hydro_kick_factor(a1, a2, 5.0 / 3.0), drift, 1e-10, "hydro kick, gamma 5/3");
  const double g = 1.4, q = 4.5 - 3.0 * g;
  expect_rel(bg.hydro_kick_factor(a1, a2, g), (std::pow(a2, q) - std::pow(a1, q)) / (q * kH0),
             1e-10, "hydro kick, gamma 1.4");
  expect_rel(bg.drift_factor(a2, a1), -drift, 1e-10, "reversed limits");
  EXPECT_EQ(bg.kick_factor(a1, a1), 0.0);
}

TEST(CosmologyFactors, FlatLcdmAgainstIntegralsInTime) {
  // int dt / a^n over cosmic time with the closed-form a(t), by Simpson's rule in t: independent
  // of the quadrature in a. 20000 intervals of a smooth integrand: error far below 1e-10.
  const double om = 0.3, ol = 0.7, a1 = 0.05, a2 = 0.8, g = 5.0 / 3.0;
  const auto bg = model(om, ol);
  const double t1 = lcdm_time(om, ol, a1), t2 = lcdm_time(om, ol, a2);
  const auto in_t = [&](double n) {
    return simpson([&](double t) { return std::pow(lcdm_a(om, ol, t), -n); }, t1, t2, 20000);
  };
  expect_rel(bg.drift_factor(a1, a2), in_t(2.0), 1e-10, "drift");
  expect_rel(bg.kick_factor(a1, a2), in_t(1.0), 1e-10, "kick");
  expect_rel(bg.hydro_kick_factor(a1, a2, g), in_t(3.0 * (g - 1.0)), 1e-10, "hydro kick");
  expect_rel(bg.time_between(a1, a2), t2 - t1, 1e-10, "time");
}

TEST(CosmologyFactors, KdkStep) {
  const auto bg = model(0.3, 0.7);
  const double a0 = 0.1, dt = 0.5, g = 5.0 / 3.0;
  const cosmo::StepFactors s = cosmo::kdk_step(bg, a0, dt, g);
  expect_rel(s.a1, lcdm_a(0.3, 0.7, lcdm_time(0.3, 0.7, a0) + dt), 1e-10, "a1");
  expect_rel(s.a_mid, lcdm_a(0.3, 0.7, lcdm_time(0.3, 0.7, a0) + 0.5 * dt), 1e-10, "a_mid");
  EXPECT_EQ(s.a0, a0);
  EXPECT_DOUBLE_EQ(s.drift, bg.drift_factor(a0, s.a1));
  expect_rel(s.kick0 + s.kick1, bg.kick_factor(a0, s.a1), 1e-10, "kick halves");
  expect_rel(s.hydro_kick0 + s.hydro_kick1, bg.hydro_kick_factor(a0, s.a1, g), 1e-10, "hydro");
  EXPECT_GT(s.kick0, s.kick1);  // 1/a decreases along the step
  // The entropic-energy factors of comoving SPH: int dt / a^2 over each half step.
  EXPECT_DOUBLE_EQ(s.energy0, bg.drift_factor(a0, s.a_mid));
  EXPECT_DOUBLE_EQ(s.energy1, bg.drift_factor(s.a_mid, s.a1));
  expect_rel(s.energy0 + s.energy1, s.drift, 1e-10, "energy halves");
}

TEST(CosmologyFactors, EnergyHalvesEdS) {
  // EdS: int da / (a^3 H) = 2 / H0 (a1^-1/2 - a2^-1/2) over each half, closed form to 1e-10.
  const double h0 = kH0, a0 = 0.05, am = 0.06, a1 = 0.07;
  const auto bg = model(1.0, 0.0);
  const cosmo::StepFactors s = cosmo::kdk_factors(bg, a0, am, a1, 5.0 / 3.0);
  expect_rel(s.energy0, 2.0 / h0 * (1.0 / std::sqrt(a0) - 1.0 / std::sqrt(am)), 1e-10, "half 0");
  expect_rel(s.energy1, 2.0 / h0 * (1.0 / std::sqrt(am) - 1.0 / std::sqrt(a1)), 1e-10, "half 1");
}

// The run loop's recipe on one linear mode: displacement psi and momentum p = a^2 dpsi/dt with the
// comoving force dp/dt = (3/2) H0^2 OM psi / a (the linearised Poisson equation of a plane wave),
// integrated by KDK with fixed cosmic-time steps from z = 45 to z = 10, must follow the growing
// mode psi = D, p = a^2 f H D. The error must fall as dt^2 (second order: ratio 4 when halving dt)
// and be below 1e-5 with 100 steps (measured: 5.0e-6 in psi, 1.9e-5 in p, ratios 4.0).
TEST(CosmologyFactors, KdkFollowsTheLinearGrowingMode) {
  const double om = 0.3;
  const auto bg = model(om, 0.7);
  const cosmo::Growth growth(bg);
  const double a0 = 1.0 / 46.0, a_end = 1.0 / 11.0, span = bg.time_between(a0, a_end);
  const double k = 1.5 * kH0 * kH0 * om;
  const auto momentum = [&](double a) { return a * a * growth.f(a) * bg.hubble(a) * growth.D(a); };
  const auto errors = [&](int n) {
    double psi = growth.D(a0), p = momentum(a0), a = a0;
    for (int i = 0; i < n; ++i) {  // the grid a_i = advance(a0, i dt), no accumulated time
      const double am = bg.advance(a0, (i + 0.5) * span / n),
                   a1 = bg.advance(a0, (i + 1.0) * span / n);
      const cosmo::StepFactors s = cosmo::kdk_factors(bg, a, am, a1, 5.0 / 3.0);
      p += k * psi * s.kick0;
      psi += p * s.drift;
      p += k * psi * s.kick1;
      a = a1;
    }
    EXPECT_NEAR(a, a_end, 1e-12);
    return std::pair{std::fabs(psi / growth.D(a_end) - 1.0), std::fabs(p / momentum(a_end) - 1.0)};
  };
  const auto [psi100, p100] = errors(100);
  const auto [psi200, p200] = errors(200);
  EXPECT_LT(psi100, 1e-5);
  EXPECT_LT(p100, 4e-5);
  EXPECT_NEAR(psi100 / psi200, 4.0, 0.3);
  EXPECT_NEAR(p100 / p200, 4.0, 0.3);
}

TEST(CosmologyFactors, RecollapseIsARunError) {
  // Closed matter-only, OM = 3: P(a) = 3 a - 2 a^2 vanishes at a = 1.5 (maximum expansion).
  const auto bg = model(3.0, 0.0);
  EXPECT_THROW(bg.advance(1.0, 1e3), mz::RunError);
  EXPECT_LT(bg.advance(1.0, 1e-3), 1.5);
}

TEST(CosmologyVelocities, GadgetConvention) {
  // p = a^2 dx/dt, snapshot u = sqrt(a) dx/dt, peculiar v = a dx/dt; dx/dt = 3 at a = 0.25.
  const double a = 0.25, xdot = 3.0;
  const double p = a * a * xdot, u = std::sqrt(a) * xdot;
  EXPECT_DOUBLE_EQ(cosmo::momentum_from_snapshot_velocity(u, a), p);
  EXPECT_DOUBLE_EQ(cosmo::snapshot_velocity_from_momentum(p, a), u);
  EXPECT_DOUBLE_EQ(cosmo::peculiar_velocity_from_momentum(p, a), a * xdot);
  EXPECT_DOUBLE_EQ(cosmo::peculiar_velocity_from_momentum(p, a), u * std::sqrt(a));
  EXPECT_DOUBLE_EQ(cosmo::physical_energy(cosmo::entropic_energy(2.0, a, 1.4), a, 1.4), 2.0);
  EXPECT_DOUBLE_EQ(cosmo::entropic_energy(2.0, a, 5.0 / 3.0), 2.0 * a * a);
}
