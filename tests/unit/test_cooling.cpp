// The KWH96 primordial rate set in collisional ionisation equilibrium, against its limits and
// against an independent calculation: the CLOUDY 07.02 CIE tables of Wiersma, Schaye & Smith 2009
// (data/cooling/wiersma09_cie.txt, n_He / n_H = 0.0786528, the column nearest X = 0.76).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "multizoom/cooling/kwh96.hpp"

namespace co = multizoom::cooling;

namespace {

struct Row {
  double T, lambda, ne;
};

// T, Lambda / n_H^2 and n_e / n_H of the table's first helium abundance.
std::vector<Row> wiersma() {
  std::ifstream in(std::string(MULTIZOOM_SOURCE_DIR) + "/data/cooling/wiersma09_cie.txt");
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    Row r{};
    if (s >> r.T >> r.lambda >> r.ne) rows.push_back(r);
  }
  return rows;
}

constexpr double kY = 0.0786528;  // the table's n_He / n_H

}  // namespace

TEST(Kwh96, LimitsOfTheIonisationState) {
  const double X = 0.76, y = co::helium_ratio(X);
  EXPECT_NEAR(y, 0.0789474, 1e-6);
  // Neutral at 3000 K (ionisation suppressed by exp(-157809 / 3000) ~ 1e-23), fully ionised at
  // 1e8 K (H0 / H ~ 1e-6 there, He+ / He ~ 1e-5): mu = 4 / (1 + 3 X) and 4 / (3 + 5 X).
  EXPECT_NEAR(co::mean_molecular_weight(3000.0, X), 4.0 / (1.0 + 3.0 * X), 1e-12);
  EXPECT_NEAR(co::mean_molecular_weight(1e8, X), 4.0 / (3.0 + 5.0 * X), 1e-5);
  for (double T : {1e3, 1e4, 3e4, 1e5, 1e6, 1e8}) {
    const auto a = co::equilibrium(T, y);
    EXPECT_NEAR(a.h0 + a.hp, 1.0, 1e-15) << T;
    EXPECT_NEAR(a.he0 + a.hep + a.hepp, y, 1e-15) << T;
    EXPECT_EQ(a.e, a.hp + a.hep + 2.0 * a.hepp) << T;
  }
  // Each ratio is the balance of its two rates.
  const auto r = co::rates(5e4);
  const auto a = co::equilibrium(5e4, y);
  EXPECT_NEAR(a.hp * r.alpha_hp / (a.h0 * r.gamma_h0), 1.0, 1e-12);
  EXPECT_NEAR(a.hep * (r.alpha_hep + r.alpha_d) / (a.he0 * r.gamma_he0), 1.0, 1e-12);
  EXPECT_NEAR(a.hepp * r.alpha_hepp / (a.hep * r.gamma_hep), 1.0, 1e-12);
}

// Fully ionised (1e9 K: H0 / H ~ 1e-7, He+ / He ~ 1e-6) only free-free emission and the
// recombinations of H+ and He++ are left, so that, by hand from KWH96's Table 1 with n_e / n_H =
// 1 + 2 y: Lambda / n_H^2 = [1.42e-27 g_ff sqrt(T) (1 + 4 y) + (8.70e-27 + 3.48e-26 y) sqrt(T)
// (T / 1e3)^-0.2 / (1 + (T / 1e6)^0.7)] (1 + 2 y). Tolerance 1e-4: the He+ and H0 terms left.
TEST(Kwh96, FullyIonisedLimit) {
  const double T = 1e9, lt = 9.0;
  const double gff = 1.1 + 0.34 * std::exp(-(5.5 - lt) * (5.5 - lt) / 3.0);
  const double shape = std::sqrt(T) * std::pow(T / 1e3, -0.2) / (1.0 + std::pow(T / 1e6, 0.7));
  const double expect =
      (1.42e-27 * gff * std::sqrt(T) * (1.0 + 4.0 * kY) + (8.70e-27 + 3.48e-26 * kY) * shape) *
      (1.0 + 2.0 * kY);
  EXPECT_NEAR(co::cooling_function(T, kY) / expect, 1.0, 1e-4);
}

// The electron fraction against CLOUDY: within 5 % from 2e4 K (hydrogen more than 90 % ionised in
// both) up, and within 0.2 % from 3e5 K where both are fully ionised (1 + 2 y; the tables' n_e /
// n_H is 1.1582 against 1 + 2 y = 1.1573 there). Below 2e4 K the steep H0 -> H+ transition
// differs by the rate fits' accuracy (Cen 1992: 10 %) times its slope and is not compared.
TEST(Kwh96, ElectronFractionAgainstWiersma2009) {
  const auto rows = wiersma();
  ASSERT_EQ(rows.size(), 352u) << "data/cooling/wiersma09_cie.txt";
  double worst = 0, worst_hot = 0;
  for (const Row& r : rows) {
    if (r.T < 2e4 || r.T > 1e8) continue;
    const double d = std::abs(co::equilibrium(r.T, kY).e / r.ne - 1.0);
    worst = std::max(worst, d);
    if (r.T >= 3e5) worst_hot = std::max(worst_hot, d);
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(worst_hot, 2e-3);
}

// The cooling function against CLOUDY. Where free-free emission dominates (T >= 1e7 K) the two
// agree to the Gaunt factors' difference (KWH96's fit against CLOUDY's exact values: < 15 %). From
// 1.5e4 K to 1e7 K KWH96 has only the H0 and He+ excitation lines, where CLOUDY has every line
// of H and He and its own atomic data: a factor 2 bounds that difference (the missing lines are
// a fraction of the H and He+ excitation they sit beside), and still catches a wrong exponent or
// coefficient (orders of magnitude) in the rate set. Measured: 1.43 at most, 6.7 % above 1e7 K.
TEST(Kwh96, CoolingFunctionAgainstWiersma2009) {
  const auto rows = wiersma();
  ASSERT_FALSE(rows.empty());
  double worst_ff = 0, worst_lines = 0;
  for (const Row& r : rows) {
    if (r.T < 1.5e4 || r.T > 1e8) continue;
    const double ratio = co::cooling_function(r.T, kY) / r.lambda;
    const double d = std::abs(std::log(ratio));
    if (r.T >= 1e7)
      worst_ff = std::max(worst_ff, std::abs(ratio - 1.0));
    else
      worst_lines = std::max(worst_lines, d);
  }
  std::printf(
      "KWH96 / Wiersma09: free-free range max |ratio - 1| = %.3f, lines range max "
      "ratio %.2f\n",
      worst_ff, std::exp(worst_lines));
  EXPECT_LT(worst_ff, 0.15);
  EXPECT_LT(worst_lines, std::log(2.0));
}

// u(T) and T(u) invert each other across the ionisation of H and He (mu changes there).
TEST(Kwh96, TemperatureOfEnergyRoundTrip) {
  const double X = 0.76;
  for (double T : {50.0, 8e3, 1.2e4, 1.5e4, 2e4, 4e4, 1e5, 1e6, 1e8}) {
    const double u = co::specific_energy(T, X);
    EXPECT_NEAR(co::temperature(u, X) / T, 1.0, 1e-10) << T;
  }
  // The neutral limit by hand: u = 3 k T / (2 mu m_p) with mu = 4 / (1 + 3 X).
  const double T = 2000.0, mu = 4.0 / (1.0 + 3.0 * X);
  EXPECT_NEAR(co::specific_energy(T, X) / (1.5 * co::kBoltzmann * T / (mu * co::kProtonMass)), 1.0,
              1e-12);
  EXPECT_EQ(co::temperature(0.0, X), 0.0);
}
