// The tabulated cooling models and their exact integration (multizoom/cooling/table.hpp):
// - wss09's nodes hold the source values of data/cooling/wiersma09_cie.txt (read here
//   independently), helium interpolated between the table's columns, metals scaled by Z / Z_sun;
// - kwh96's nodes hold the rate formulas' values (kwh96.hpp) exactly, and between nodes the
//   power-law interpolation stays within 1 % of them (0.01 dex nodes);
// - u(T) and T(u) are inverse to round-off, with mu between its neutral and ionised limits;
// - the exact integration against an independent numerical integration (RK4 in ln u with steps
//   far below the cooling time) of the same tabulated law, for steps from 1e-3 to 1e3 cooling
//   times: within 1e-6 relative (the RK4 error at 20000 steps); two half steps equal one step
//   (the integration is exact, so it composes) to 1e-10; it never heats and stops at the floor,
//   for a finite budget as for an endless one.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "multizoom/cooling/kwh96.hpp"
#include "multizoom/cooling/table.hpp"

namespace co = multizoom::cooling;

namespace {

std::vector<std::array<double, 25>> source_rows() {
  std::ifstream in(std::string(MULTIZOOM_SOURCE_DIR) + "/data/cooling/wiersma09_cie.txt");
  std::vector<std::array<double, 25>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::array<double, 25> r{};
    bool ok = true;
    for (double& v : r) ok = ok && static_cast<bool>(s >> v);
    if (ok) rows.push_back(r);
  }
  return rows;
}

// du/dt = -c Lambda(T(u), Z) by RK4 in ln u (n steps over dt), stopping at the floor.
double rk4(const co::CoolingTable& t, double u, double c, double Z, double dt, int n) {
  auto rate = [&](double lu) {
    const double uu = std::exp(lu);
    return -c * t.lambda(t.temperature(uu), Z) / uu;
  };
  double lu = std::log(u);
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {
    const double k1 = rate(lu), k2 = rate(lu + 0.5 * h * k1), k3 = rate(lu + 0.5 * h * k2),
                 k4 = rate(lu + h * k3);
    lu += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return std::exp(lu);
}

}  // namespace

TEST(CoolingTable, Wss09NodesAreTheSourceValues) {
  const auto rows = source_rows();
  ASSERT_EQ(rows.size(), 352u);
  const double X = 0.745, zsun = 0.0129;  // n_He / n_H = 0.0856: between columns 2 and 3
  const co::CoolingTable t(co::Model::Wss09, X, zsun);
  ASSERT_EQ(t.size(), rows.size());
  const double y = co::helium_ratio(X);
  const double he[7] = {0.0786528, 0.0830474, 0.0875605, 0.0921968, 0.0969616, 0.10186, 0.106898};
  int c = 0;
  while (c < 5 && y > he[c + 1]) ++c;
  const double w = std::min(1.0, (y - he[c]) / (he[c + 1] - he[c]));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    EXPECT_NEAR(t.node_temperature(k), r[0], 1e-12 * r[0]);
    const double hhe = std::max(0.0, (1 - w) * r[1 + 2 * c] + w * r[3 + 2 * c]);
    EXPECT_DOUBLE_EQ(t.node_lambda_hhe(k), hhe) << "T = " << r[0];
    EXPECT_DOUBLE_EQ(t.node_lambda_metals(k), std::max(0.0, r[15])) << "T = " << r[0];
    // Lambda(T_k, Z) = Lambda_HHe + (Z / Z_sun) Lambda_metals at the nodes.
    for (double Z : {0.0, 0.1 * zsun, zsun, 3 * zsun})
      EXPECT_NEAR(t.lambda(r[0] * (1 + 1e-13), Z), hhe + Z / zsun * std::max(0.0, r[15]),
                  1e-9 * (hhe + Z / zsun * std::max(0.0, r[15])) + 1e-40);
  }
}

TEST(CoolingTable, Kwh96NodesAndInterpolation) {
  const double X = 0.76, y = co::helium_ratio(X);
  const co::CoolingTable t(co::Model::Kwh96, X, 0.0129);
  for (double lt = 4.0; lt <= 8.0; lt += 0.01) {
    const double T = std::pow(10.0, lt);
    const double exact = co::cooling_function(T, y);
    // Nodes every 0.01 dex: the power law between them is within 1 % of the formulas (the
    // steepest part, just above 1e4 K, curves by about that much across one bin).
    EXPECT_NEAR(t.lambda(T, 0.0), exact, 1e-2 * exact) << "T = " << T;
    EXPECT_NEAR(t.mu(T), co::mean_molecular_weight(T, X), 2e-3) << "T = " << T;
  }
}

TEST(CoolingTable, EnergyAndTemperatureAreInverse) {
  for (auto m : {co::Model::Kwh96, co::Model::Wss09}) {
    const co::CoolingTable t(m, 0.76, 0.0129);
    const double mu_neutral = 4.0 / (1.0 + 3.0 * 0.76), mu_ionised = 4.0 / (3.0 + 5.0 * 0.76);
    for (double lt = 1.0; lt <= 10.0; lt += 0.037) {
      const double T = std::pow(10.0, lt);
      EXPECT_NEAR(t.temperature(t.energy(T)), T, 1e-11 * T) << co::model_name(m) << " T = " << T;
      EXPECT_GE(t.mu(T), mu_ionised * (1 - 1e-3));
      EXPECT_LE(t.mu(T), mu_neutral * (1 + 1e-3));
    }
    EXPECT_NEAR(t.mu(1e8), mu_ionised, 1e-3);
    EXPECT_NEAR(t.mu(1e3), mu_neutral, 1e-3);
    EXPECT_EQ(t.temperature(0.0), 0.0);
  }
}

TEST(CoolingTable, ExactIntegrationAgainstRungeKutta) {
  for (auto m : {co::Model::Kwh96, co::Model::Wss09}) {
    const co::CoolingTable t(m, 0.76, 0.0129);
    for (double Z : {0.0, 0.0129}) {
      if (m == co::Model::Kwh96 && Z > 0) continue;
      for (double T0 : {3e4, 2e5, 1e6, 1e7}) {
        const double u0 = t.energy(T0);
        const double n_h = 0.1, rho = n_h * co::kProtonMass / 0.76, c = n_h * n_h / rho;
        const double tc = t.cooling_time(u0, c, Z);
        for (double f : {1e-3, 1e-1, 1.0}) {
          const double dt = f * tc;
          const double exact = t.cool(u0, c, Z, dt);
          EXPECT_LE(exact, u0);
          const double ref = rk4(t, u0, c, Z, dt, 20000);
          EXPECT_NEAR(exact, ref, 1e-6 * ref)
              << co::model_name(m) << " Z " << Z << " T0 " << T0 << " dt/t_cool " << f;
          // Composition: one step equals two half steps.
          const double half = t.cool(t.cool(u0, c, Z, 0.5 * dt), c, Z, 0.5 * dt);
          EXPECT_NEAR(exact, half, 1e-10 * exact);
        }
        // A long finite step (c dt = 1e45, beyond the time to reach wss09's H+He floor) and an
        // endless one (c dt overflows to infinity) end at or above the floor (the lowest node
        // above which Lambda > 0: about 520 K for wss09's H+He; with metals or for kwh96's
        // exponential tail Lambda stays positive to 100 K), never below the grid.
        for (double tau : {1e45, 1e300 * c}) {
          const double end = t.cool(u0, c, Z, tau / c);
          EXPECT_LT(t.temperature(end), 1.2e4);
          EXPECT_GE(t.temperature(end), 99.0);
          EXPECT_LE(t.cool(end, c, Z, tau / c), end);
          if (m == co::Model::Wss09 && Z == 0) {
            // The floor node exactly, and it stays there.
            std::size_t k = t.size() - 1;
            while (k > 0 && t.node_lambda_hhe(k - 1) > 0) --k;
            EXPECT_NEAR(t.temperature(end), t.node_temperature(k), 1e-9 * t.node_temperature(k))
                << "T0 " << T0 << " tau " << tau;
            EXPECT_GT(t.node_temperature(k), 400.0);
            EXPECT_LT(t.node_temperature(k), 600.0);
            EXPECT_EQ(t.cool(end, c, Z, tau / c), end);
          }
        }
      }
    }
  }
}

TEST(CoolingTable, FirstOrderForShortSteps) {
  // dt << t_cool: u0 - u1 = c Lambda(T0) dt to first order (relative 1e-5 at dt = 1e-6 t_cool).
  const co::CoolingTable t(co::Model::Wss09, 0.76, 0.0129);
  const double c = 1e22;
  for (double T0 : {2e4, 3e5, 5e7}) {
    const double u0 = t.energy(T0);
    const double dt = 1e-6 * t.cooling_time(u0, c, 0.0129);
    const double du = u0 - t.cool(u0, c, 0.0129, dt);
    const double expect = c * t.lambda(T0, 0.0129) * dt;
    EXPECT_NEAR(du, expect, 1e-5 * expect) << "T0 = " << T0;
  }
}

TEST(CoolingTable, ModelNames) {
  co::Model m{};
  EXPECT_TRUE(co::parse_model("wss09", m));
  EXPECT_EQ(m, co::Model::Wss09);
  EXPECT_TRUE(co::parse_model("kwh96", m));
  EXPECT_EQ(m, co::Model::Kwh96);
  EXPECT_FALSE(co::parse_model("sd93", m));
}
