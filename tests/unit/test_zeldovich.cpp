// Linear power spectra, Gaussian random fields and Zel'dovich displacements (src/ics/spectrum.hpp,
// zeldovich.hpp) and the power-spectrum estimator (src/powerspectrum): against closed forms
// (sigma of a power law), the statistics of Gaussian fields (chi-square of the shell powers against
// the input spectrum with cosmic-variance errors), and the Zel'dovich relation div psi = -delta.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "multizoom/ics/spectrum.hpp"
#include "multizoom/ics/zeldovich.hpp"
#include "multizoom/powerspectrum/powerspectrum.hpp"

namespace ics = multizoom::ics;
namespace ps = multizoom::powerspectrum;

namespace {

// Expected shell means: the input P averaged over the same modes as the estimator bins (bins
// centred on integer multiples of k_f, half-space weights), written out independently.
std::vector<double> expected_shells(int n, double L, const std::function<double(double)>& P) {
  std::vector<double> sum(n / 2, 0), cnt(n / 2, 0);
  const double kf = 2 * std::numbers::pi / L;
  for (int i = -n / 2 + 1; i < n / 2; ++i)
    for (int j = -n / 2 + 1; j < n / 2; ++j)
      for (int l = -n / 2 + 1; l < n / 2; ++l) {
        const double kk = std::sqrt(double(i) * i + double(j) * j + double(l) * l);
        const int b = static_cast<int>(std::floor(kk + 0.5)) - 1;
        if (b < 0 || b >= n / 2) continue;
        sum[b] += P(kk * kf);
        cnt[b] += 1;
      }
  for (int b = 0; b < n / 2; ++b) sum[b] = cnt[b] > 0 ? sum[b] / cnt[b] : 0;
  return sum;
}

// chi^2 per bin of measured shell powers against the expected ones, error P / sqrt(modes), over
// shells with k below k_max (Nyquist-plane modes are zero in the field: shells touching them are
// excluded by k_max <= k_Nyquist / 2... the caller chooses).
double chi2_per_bin(const ps::Spectrum& s, const std::vector<double>& expect, double kmax,
                    int& bins) {
  double chi2 = 0;
  bins = 0;
  for (std::size_t b = 0; b < s.k.size(); ++b) {
    if (s.k[b] > kmax) break;
    const double e = expect[b];
    chi2 += (s.power[b] - e) * (s.power[b] - e) / (e * e / s.modes[b]);
    ++bins;
  }
  return chi2 / bins;
}

}  // namespace

TEST(Spectrum, SigmaOfAPowerLawMatchesTheClosedForm) {
  // P = A k^-2: sigma^2(R) = A / (2 pi^2 R) int_0^inf W(x)^2 dx = A / (2 pi^2 R) 3 pi / 5.
  ics::LinearSpectrum s = ics::LinearSpectrum::power_law(-2.0);
  const double R = 8.0;
  const double exact =
      std::sqrt(3.0 * std::numbers::pi / 5.0 / (2 * std::numbers::pi * std::numbers::pi * R));
  EXPECT_NEAR(s.sigma(R), exact, 1e-6 * exact);
  s.normalise(R, 0.8);
  EXPECT_NEAR(s.sigma(R), 0.8, 1e-9);
  EXPECT_NEAR(s.sigma(2 * R), 0.8 / std::sqrt(2.0), 1e-6);  // sigma ~ R^-(n+3)/2
}

TEST(Spectrum, TableReproducesThePowerLaw) {
  // A table of k^-2 over 1e-8 < k < 1e5, log-log interpolated: the same P and sigma (for n = -2
  // sigma^2 gathers int W^2 dk evenly at low k: the table's lower end drops 1e-8 R / 1.88 ~ 4e-8
  // of it).
  const auto file = std::filesystem::temp_directory_path() / "mz_pk_table.txt";
  {
    std::ofstream out(file);
    out.precision(17);
    out << "# k P(k)\n";
    for (double lk = -8; lk <= 5.0001; lk += 0.05)
      out << std::pow(10, lk) << " " << std::pow(10, -2 * lk) << "\n";
  }
  const ics::LinearSpectrum t = ics::LinearSpectrum::table(file);
  const ics::LinearSpectrum p = ics::LinearSpectrum::power_law(-2.0);
  EXPECT_NEAR(t(0.37), p(0.37), 1e-9 * p(0.37));
  EXPECT_NEAR(t.sigma(8.0), p.sigma(8.0), 1e-5 * p.sigma(8.0));
  std::filesystem::remove(file);
}

TEST(GaussianField, ShellPowersFollowTheInputSpectrum) {
  // Each shell's mean |delta_k|^2 is an average of `modes` exponential deviates: relative error
  // 1 / sqrt(modes). chi^2 per bin ~ 1 +- sqrt(2 / bins); 1.5 is > 4 sigma for 15 bins.
  const int n = 32;
  const double L = 100.0;
  ics::LinearSpectrum s = ics::LinearSpectrum::power_law(-2.0);
  s.normalise(8.0, 0.8);
  const auto P = [&](double k) { return s(k); };
  const ics::GaussianField f = ics::gaussian_field(n, L, P, 42);
  const ics::Grid delta = ics::density(f);
  const ps::Spectrum m = ps::field_spectrum(delta, n, L);
  int bins = 0;
  // Shells below k_Nyquist - k_f / 2 hold no Nyquist-plane modes (zeroed by the generator).
  const double chi2 =
      chi2_per_bin(m, expected_shells(n, L, P), m.k_nyquist - 0.5 * m.k_fundamental, bins);
  EXPECT_GT(bins, 10);
  EXPECT_LT(chi2, 1.5) << "chi2 per bin over " << bins << " bins";
  EXPECT_GT(chi2, 0.3);  // not suspiciously perfect either
  // Another seed gives another realisation, the same seed the same one.
  EXPECT_EQ(ics::density(ics::gaussian_field(n, L, P, 42)), delta);
  EXPECT_NE(ics::density(ics::gaussian_field(n, L, P, 43)), delta);
}

TEST(Zeldovich, DisplacementHasMinusTheDensityAsDivergence) {
  // div psi by central differences of the grid fields against delta: the spectral relation holds
  // exactly; central differences multiply each mode by sin(k dx) / (k dx), so the comparison is
  // made with a steep spectrum (power in the lowest modes): agreement to a few percent.
  const int n = 32;
  const double L = 1.0;
  const auto P = [](double k) { return k < 2 * 2 * std::numbers::pi ? 1e-6 : 0.0; };
  const ics::GaussianField f = ics::gaussian_field(n, L, P, 7);
  const ics::Grid d = ics::density(f);
  const auto psi = ics::displacement(f);
  const double dx = L / n;
  auto at = [n](int i, int j, int k) {
    return (static_cast<std::size_t>((i + n) % n) * n + (j + n) % n) * n + (k + n) % n;
  };
  double num = 0, den = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double div =
            (psi[0][at(i + 1, j, k)] - psi[0][at(i - 1, j, k)] + psi[1][at(i, j + 1, k)] -
             psi[1][at(i, j - 1, k)] + psi[2][at(i, j, k + 1)] - psi[2][at(i, j, k - 1)]) /
            (2 * dx);
        num += (div + d[at(i, j, k)]) * (div + d[at(i, j, k)]);
        den += d[at(i, j, k)] * d[at(i, j, k)];
      }
  EXPECT_LT(std::sqrt(num / den), 0.03);
}

namespace {

// Particles on the n^3 grid moved by the displacement of f.
void displaced_grid(const ics::GaussianField& f, std::vector<double>& x, std::vector<double>& y,
                    std::vector<double>& z, std::vector<double>& m) {
  const int n = f.n;
  const double L = f.box;
  const auto psi = ics::displacement(f);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const std::size_t c = (static_cast<std::size_t>(i) * n + j) * n + k;
        auto wrap = [L](double v) { return v - L * std::floor(v / L); };
        x.push_back(wrap((i + 0.5) * L / n + psi[0][c]));
        y.push_back(wrap((j + 0.5) * L / n + psi[1][c]));
        z.push_back(wrap((k + 0.5) * L / n + psi[2][c]));
        m.push_back(1.0);
      }
}

}  // namespace

TEST(Zeldovich, DisplacedGridParticlesHaveTheInputPower) {
  // Particles on the grid moved by a small psi (linear regime: r.m.s. psi ~ 2% of a cell): their
  // power, by CIC on a grid twice as fine (so that the window's aliasing stays small below the
  // particles' k_Nyquist / 2) and deconvolved, follows the input spectrum there within cosmic
  // variance (chi^2 per bin < 1.5: > 3 sigma for 7 bins).
  const int n = 32;
  const double L = 1.0;
  ics::LinearSpectrum s = ics::LinearSpectrum::power_law(-2.0);
  s.normalise(0.1, 0.02);
  const auto P = [&](double k) { return s(k); };
  const ics::GaussianField f = ics::gaussian_field(n, L, P, 3);
  std::vector<double> x, y, z, m;
  displaced_grid(f, x, y, z, m);
  const ps::Spectrum sp =
      ps::particle_spectrum(x.data(), y.data(), z.data(), m.data(), x.size(), 2 * n, L);
  int bins = 0;
  const double chi2 = chi2_per_bin(sp, expected_shells(2 * n, L, P), 0.25 * sp.k_nyquist, bins);
  EXPECT_GE(bins, 7);
  EXPECT_LT(chi2, 1.5) << "chi2 per bin over " << bins << " bins";
}

TEST(Zeldovich, DisplacedParticlesTraceTheDensityWithItsSign) {
  // With power only in the lowest modes (where the CIC window is ~1) the particles' CIC density
  // contrast equals +delta of the field to first order: correlation > 0.95 (a sign error in psi
  // would give -1).
  const int n = 32;
  const double L = 1.0;
  const auto P = [](double k) { return k < 3 * 2 * std::numbers::pi ? 2e-7 : 0.0; };
  const ics::GaussianField f = ics::gaussian_field(n, L, P, 5);
  std::vector<double> x, y, z, m;
  displaced_grid(f, x, y, z, m);
  const auto rho = ps::cic_contrast(x.data(), y.data(), z.data(), m.data(), x.size(), n, L);
  const ics::Grid d = ics::density(f);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t c = 0; c < d.size(); ++c) {
    sab += rho[c] * d[c];
    saa += rho[c] * rho[c];
    sbb += d[c] * d[c];
  }
  EXPECT_GT(sab / std::sqrt(saa * sbb), 0.95);
}

TEST(Zeldovich, ShiftedDisplacementIsTheFieldBetweenGridPoints) {
  // A shift of one whole cell is the grid rolled by one cell along every axis (to rounding); half
  // a cell lies between: for low modes, close to the mean of the two neighbours along the diagonal.
  const int n = 16;
  const auto P = [](double k) { return k < 3 * 2 * std::numbers::pi ? 1e-6 : 0.0; };
  const ics::GaussianField f = ics::gaussian_field(n, 1.0, P, 9);
  const auto a = ics::displacement(f), b = ics::displacement(f, 1.0), h = ics::displacement(f, 0.5);
  auto at = [n](int i, int j, int k) {
    return (static_cast<std::size_t>((i + n) % n) * n + (j + n) % n) * n + (k + n) % n;
  };
  double amax = 0, worst = 0, mid = 0;
  for (double v : a[0]) amax = std::max(amax, std::abs(v));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        worst = std::max(worst, std::abs(b[0][at(i, j, k)] - a[0][at(i + 1, j + 1, k + 1)]));
        const double avg = 0.5 * (a[0][at(i, j, k)] + a[0][at(i + 1, j + 1, k + 1)]);
        mid = std::max(mid, std::abs(h[0][at(i, j, k)] - avg));
      }
  EXPECT_LT(worst, 1e-12 * amax);
  EXPECT_LT(mid, 0.1 * amax);
}

TEST(Zeldovich, RefinedDisplacementMatchesTheCoarseOneOnItsPoints) {
  // The zero-padded (2n)^3 evaluation at (j / 2 + 1/2 + shift) dx equals the n^3 one at the
  // points it shares (odd j with shift -1/2: the cell centres), to rounding.
  const int n = 16;
  const auto f = ics::gaussian_field(
      n, 10.0, [](double k) { return 1.0 / (k * k); }, 3);
  const auto coarse = ics::displacement(f, 0.0);
  const auto fine = ics::displacement(f, -0.5, 2);
  const std::size_t m = 2 * n;
  double err = 0, scale = 0;
  for (int a = 0; a < 3; ++a)
    for (std::size_t i = 0; i < std::size_t(n); ++i)
      for (std::size_t j = 0; j < std::size_t(n); ++j)
        for (std::size_t l = 0; l < std::size_t(n); ++l) {
          const double c = coarse[a][(i * n + j) * n + l];
          const double v = fine[a][((2 * i + 1) * m + 2 * j + 1) * m + 2 * l + 1];
          err = std::max(err, std::abs(v - c));
          scale = std::max(scale, std::abs(c));
        }
  EXPECT_LT(err, 1e-12 * scale);
}

TEST(Zeldovich, ExcludedModesAreZeroAndTheOthersUnchanged) {
  // exclude_below zeroes the cube max |k_i| < k_c and keeps every other mode of the realisation.
  const int n = 16;
  const double L = 10.0, kc = 2 * std::numbers::pi / L * 4;
  auto P = [](double k) { return 1.0 / (k * k); };
  const auto full = ics::gaussian_field(n, L, P, 5);
  const auto cut = ics::gaussian_field(n, L, P, 5, kc);
  const int nh = n / 2 + 1;
  int zeroed = 0, kept = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < nh; ++l) {
        const int si = i <= n / 2 ? i : i - n, sj = j <= n / 2 ? j : j - n;
        const std::size_t idx = (std::size_t(i) * n + j) * nh + l;
        if (std::max({std::abs(si), std::abs(sj), l}) < 4) {
          EXPECT_EQ(cut.modes[idx][0], 0.0);
          EXPECT_EQ(cut.modes[idx][1], 0.0);
          ++zeroed;
        } else {
          EXPECT_EQ(cut.modes[idx][0], full.modes[idx][0]);
          EXPECT_EQ(cut.modes[idx][1], full.modes[idx][1]);
          ++kept;
        }
      }
  EXPECT_GT(zeroed, 0);
  EXPECT_GT(kept, 0);
}

namespace {

// A field of cosine waves delta = sum A cos(k . (x - dx / 2)) set directly in the r2c layout
// (cell-centre convention of gaussian_field: mode m_k = n^3 A / 2 at +k and at -k).
ics::GaussianField waves(int n, double L, const std::vector<std::array<int, 4>>& w) {
  ics::GaussianField f;
  f.n = n;
  f.box = L;
  const int nh = n / 2 + 1;
  f.modes.assign(std::size_t(n) * n * nh, {0.0, 0.0});
  for (const auto& [i, j, l, a] : w) {
    const double amp = double(n) * n * n * a * 1e-3 / 2;
    f.modes[(std::size_t((i + n) % n) * n + (j + n) % n) * nh + l][0] += amp;
    if (l == 0) f.modes[(std::size_t((n - i) % n) * n + (n - j) % n) * nh][0] += amp;
  }
  return f;
}

}  // namespace

TEST(SecondOrder, APlaneWaveHasNoSecondOrderDisplacement) {
  // One plane wave: phi depends on one coordinate, so every phi_,ii phi_,jj (i != j) and phi_,ij
  // vanish and psi2 = 0 (to rounding relative to psi1^2 k).
  const int n = 16;
  const double L = 2 * std::numbers::pi;
  for (const auto& w : std::vector<std::array<int, 4>>{{2, 0, 0, 5}, {1, 1, 0, 5}, {1, 2, 3, 5}}) {
    const auto psi2 = ics::displacement(ics::second_order_source(waves(n, L, {w})));
    double mx = 0;
    for (const auto& g : psi2)
      for (double v : g) mx = std::max(mx, std::abs(v));
    EXPECT_LT(mx, 1e-17) << w[0] << w[1] << w[2];  // psi1^2 k ~ 2.5e-5
  }
}

TEST(SecondOrder, TwoCrossedWavesMatchTheAnalyticTerm) {
  // delta = A cos(k1 x') + B cos(k2 y'): phi = -A cos(k1 x') / k1^2 - B cos(k2 y') / k2^2, the
  // source phi_,xx phi_,yy = A B cos(k1 x') cos(k2 y'), so phi2 = -A B cos cos / (k1^2 + k2^2)
  // and psi2 = grad phi2 = A B / (k1^2 + k2^2) (k1 sin(k1 x') cos(k2 y'),
  // k2 cos(k1 x') sin(k2 y'), 0).
  const int n = 16;
  const double L = 2 * std::numbers::pi, dx = L / n;
  const double A = 3e-3, B = 2e-3, k1 = 1, k2 = 2;
  const auto psi2 =
      ics::displacement(ics::second_order_source(waves(n, L, {{1, 0, 0, 3}, {0, 2, 0, 2}})));
  double err = 0, scale = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < n; ++l) {
        const std::size_t c = (std::size_t(i) * n + j) * n + l;
        const double x = i * dx, y = j * dx, f = A * B / (k1 * k1 + k2 * k2);
        const double e[3] = {f * k1 * std::sin(k1 * x) * std::cos(k2 * y),
                             f * k2 * std::cos(k1 * x) * std::sin(k2 * y), 0.0};
        for (int a = 0; a < 3; ++a) {
          err = std::max(err, std::abs(psi2[a][c] - e[a]));
          scale = std::max(scale, std::abs(e[a]));
        }
      }
  EXPECT_GT(scale, 1e-6);
  EXPECT_LT(err, 1e-10 * scale);
}
