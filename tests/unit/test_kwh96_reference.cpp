// The KWH96 rate set (multizoom/cooling/kwh96.hpp) against an independent reference table,
// tests/data/cooling/kwh96_reference.txt, written by tests/data/cooling/kwh96_reference.py (numpy)
// from the published formulas of Katz, Weinberg & Hernquist 1996 (ApJS 105, 19): Table 2 (the
// recombination and collisional-ionisation rates, Cen 1992 / Black 1981), eqs. (33)-(38) (the
// ionisation balance without a UV background) and Table 1 with eq. (23) (the cooling rates and
// the free-free Gaunt factor), as implemented in two public codes, not in this repository:
//   - GADGET-4, src/cooling_sfr/cooling.cc (github.com/weiguangcui/Gadget4 @ 226f62e5): Table 2
//     in MakeRateTable() lines 486-539, eqs. (33)-(38) in find_abundances_and_rates() lines
//     305-324, the cooling in CoolingRate() lines 421-437;
//   - Cholla, src/cooling/cooling_cuda.cu, primordial_cool() (github.com/cholla-hydro/cholla @
//     8478c9ed): Table 2 lines 217-224, the abundances lines 258-263, Table 1 lines 267-278.
// At log10 T = 4, 4.25, ..., 8 and X = 0.76 (y = n_He / n_H = (1 - X) / (4 X)).
//
// Tolerance: 1e-8 relative. Both sides evaluate the same closed-form formulas in double precision
// (kwh96.cpp re-evaluated in Python against the script: 2e-16 for the rates, 1e-13 for n_H+ at
// 1e4 K, where kwh96.cpp forms 1 - n_H0 of a nearly neutral gas and the script Gamma_H0 /
// (alpha_H+ + Gamma_H0)); the table's 10 significant digits add at most 5e-10. Abundances also
// pass within an absolute floor of 1e-30 (1 + y), i.e. 1e-30 of all nuclei: only n_He++ at 1e4 K
// (1.1e-35) is below it.
//
// Differences found between the sources and src/cooling/kwh96.cpp (none is a bug in kwh96.cpp):
//   - Gaunt factor: Cholla (line 277) writes exp(-(5.5 - log(T))^2 / 3) with the natural log;
//     GADGET-4 (lines 465, 511) and KWH96 eq. (23) use log10 T, as kwh96.cpp does. The reference
//     follows log10 (Cholla's ln puts the Gaunt bump at 245 K instead of 3e5 K: its slip).
//   - GADGET-4 writes Table 1 as energies times the Table 2 rates (2.18e-11 Gamma_H0, 3.94e-11
//     Gamma_He0, 8.72e-11 Gamma_He+, 1.036e-16 T alpha, 6.526e-11 alpha_d) and its free-free as
//     1.43e-27 (1.42e-27 only above 1e9 K): a legitimate variant, the published coefficients
//     being those products rounded. Per term the ratio GADGET-4 / published lies in
//     [0.99970, 1.00705] (free-free 1.00704, H0 ionisation 1.00417, He+ recombination 1.00258),
//     so the total does too: column lambda_g4 is tested against that interval, not at 1e-8.
//   - KWH96's Compton term is left out by kwh96.cpp and the reference alike (no radiation field).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "multizoom/cooling/kwh96.hpp"

namespace co = multizoom::cooling;

namespace {

// The table's columns, in order (see its header).
struct Row {
  double log_t, t;
  double alpha_hp, alpha_hep, alpha_d, alpha_hepp, gamma_h0, gamma_he0, gamma_hep;
  double h0, hp, he0, hep, hepp, e;
  double lambda, lambda_g4;
};

struct Reference {
  double y = 0;  // n_He / n_H, from the header line "# X = 0.76  y = ... = <y>"
  std::vector<Row> rows;
};

Reference reference() {
  const std::string path =
      std::string(MULTIZOOM_SOURCE_DIR) + "/tests/data/cooling/kwh96_reference.txt";
  std::ifstream in(path);
  Reference ref;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# X = ", 0) == 0) {
      ref.y = std::stod(line.substr(line.rfind('=') + 1));
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Row r{};
    if (s >> r.log_t >> r.t >> r.alpha_hp >> r.alpha_hep >> r.alpha_d >> r.alpha_hepp >>
        r.gamma_h0 >> r.gamma_he0 >> r.gamma_hep >> r.h0 >> r.hp >> r.he0 >> r.hep >> r.hepp >>
        r.e >> r.lambda >> r.lambda_g4)
      ref.rows.push_back(r);
  }
  return ref;
}

constexpr double kX = 0.76;
constexpr double kRel = 1e-8;  // relative tolerance: same formulas, double precision both sides

// |got - want| within kRel |want| plus an absolute floor.
::testing::AssertionResult agrees(const char* what, double log_t, double got, double want,
                                  double absolute = 0.0) {
  const double tol = kRel * std::abs(want) + absolute;
  if (std::abs(got - want) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << what << " at log10 T = " << log_t << ": multizoom " << got << ", reference " << want
         << ", relative difference " << (got - want) / want << " (tolerance " << kRel << ")";
}

}  // namespace

// The table is the one described: 17 rows at log10 T = 4, 4.25, ..., 8, y of X = 0.76.
TEST(Kwh96Reference, TableIsComplete) {
  const Reference ref = reference();
  ASSERT_EQ(ref.rows.size(), 17u) << "tests/data/cooling/kwh96_reference.txt";
  for (std::size_t i = 0; i < ref.rows.size(); ++i)
    EXPECT_EQ(ref.rows[i].log_t, 4.0 + 0.25 * static_cast<double>(i));
  EXPECT_NEAR(co::helium_ratio(kX) / ref.y, 1.0, kRel);
}

// KWH96 Table 2: the seven rate coefficients.
TEST(Kwh96Reference, RatesMatchTable2) {
  const Reference ref = reference();
  ASSERT_FALSE(ref.rows.empty());
  for (const Row& w : ref.rows) {
    const double T = std::pow(10.0, w.log_t);  // log10 T is exact in the file, T is rounded
    const co::Rates r = co::rates(T);
    EXPECT_TRUE(agrees("alpha_H+", w.log_t, r.alpha_hp, w.alpha_hp));
    EXPECT_TRUE(agrees("alpha_He+", w.log_t, r.alpha_hep, w.alpha_hep));
    EXPECT_TRUE(agrees("alpha_d", w.log_t, r.alpha_d, w.alpha_d));
    EXPECT_TRUE(agrees("alpha_He++", w.log_t, r.alpha_hepp, w.alpha_hepp));
    EXPECT_TRUE(agrees("Gamma_H0", w.log_t, r.gamma_h0, w.gamma_h0));
    EXPECT_TRUE(agrees("Gamma_He0", w.log_t, r.gamma_he0, w.gamma_he0));
    EXPECT_TRUE(agrees("Gamma_He+", w.log_t, r.gamma_hep, w.gamma_hep));
  }
}

// KWH96 eqs. (33)-(38) without photo-ionisation: the abundances per n_H.
TEST(Kwh96Reference, EquilibriumAbundancesMatch) {
  const Reference ref = reference();
  ASSERT_FALSE(ref.rows.empty());
  const double y = co::helium_ratio(kX);
  const double absolute = 1e-30 * (1.0 + y);  // 1e-30 of all nuclei
  for (const Row& w : ref.rows) {
    const co::Abundances a = co::equilibrium(std::pow(10.0, w.log_t), y);
    EXPECT_TRUE(agrees("n_H0", w.log_t, a.h0, w.h0, absolute));
    EXPECT_TRUE(agrees("n_H+", w.log_t, a.hp, w.hp, absolute));
    EXPECT_TRUE(agrees("n_He0", w.log_t, a.he0, w.he0, absolute));
    EXPECT_TRUE(agrees("n_He+", w.log_t, a.hep, w.hep, absolute));
    EXPECT_TRUE(agrees("n_He++", w.log_t, a.hepp, w.hepp, absolute));
    EXPECT_TRUE(agrees("n_e", w.log_t, a.e, w.e, absolute));
  }
}

// KWH96 Table 1 with eq. (23)'s Gaunt factor: Lambda / n_H^2, the published coefficients.
TEST(Kwh96Reference, CoolingFunctionMatchesTable1) {
  const Reference ref = reference();
  ASSERT_FALSE(ref.rows.empty());
  const double y = co::helium_ratio(kX);
  for (const Row& w : ref.rows)
    EXPECT_TRUE(agrees("Lambda / n_H^2", w.log_t, co::cooling_function(std::pow(10.0, w.log_t), y),
                       w.lambda));
}

// GADGET-4's form of Table 1 (energy x rate, free-free 1.43e-27): a legitimate variant whose
// per-term ratios to the published coefficients lie in [0.99970, 1.00705], so its total must
// too (the table's: 1.00001 ... 1.00691): a check of the published coefficients against the Table 2
// rates times the transition energies, to their rounding.
TEST(Kwh96Reference, CoolingFunctionWithinGadget4Variant) {
  const Reference ref = reference();
  ASSERT_FALSE(ref.rows.empty());
  const double y = co::helium_ratio(kX);
  double lo = 2.0, hi = 0.0;
  for (const Row& w : ref.rows) {
    const double ratio = w.lambda_g4 / co::cooling_function(std::pow(10.0, w.log_t), y);
    EXPECT_GE(ratio, 0.99970) << "log10 T = " << w.log_t;
    EXPECT_LE(ratio, 1.00705) << "log10 T = " << w.log_t;
    lo = std::min(lo, ratio);
    hi = std::max(hi, ratio);
  }
  std::printf("GADGET-4 form / KWH96 Table 1: ratio %.5f ... %.5f\n", lo, hi);
}
