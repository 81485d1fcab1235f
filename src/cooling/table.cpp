#include "multizoom/cooling/table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "multizoom/cooling/kwh96.hpp"

namespace multizoom::cooling {

namespace {

// The helium abundances n_He / n_H of the seven H+He column pairs of the Wiersma et al. (2009)
// CIE table (data/cooling/README.md).
constexpr std::array<double, 7> kWiersmaHelium = {0.0786528, 0.0830474, 0.0875605, 0.0921968,
                                                  0.0969616, 0.10186,   0.106898};

// KWH96 is evaluated on nodes 0.01 dex apart from 10^2 to 10^9 K.
constexpr double kKwhLogMin = 2.0, kKwhLogMax = 9.0, kKwhStep = 0.01;

// (e^{g s} - 1) / g, and s where g -> 0.
double evolution(double g, double s) {
  return std::abs(g * s) < 1e-8 ? s * (1.0 + 0.5 * g * s) : std::expm1(g * s) / g;
}

// The inverse of evolution in s.
double evolution_inverse(double g, double e) {
  return std::abs(g * e) < 1e-8 ? e * (1.0 - 0.5 * g * e) : std::log1p(g * e) / g;
}

}  // namespace

bool parse_model(const std::string& name, Model& out) {
  if (name == "kwh96") {
    out = Model::Kwh96;
    return true;
  }
  if (name == "wss09") {
    out = Model::Wss09;
    return true;
  }
  return false;
}

std::string model_name(Model m) {
  return m == Model::Kwh96 ? "kwh96" : "wss09";
}

CoolingTable::CoolingTable(Model model, double hydrogen_fraction, double solar_metallicity)
    : model_(model), x_(hydrogen_fraction), zsun_(solar_metallicity) {
  const double y = helium_ratio(x_);
  if (model == Model::Kwh96) {
    const int n = static_cast<int>(std::lround((kKwhLogMax - kKwhLogMin) / kKwhStep)) + 1;
    for (int k = 0; k < n; ++k) {
      const double T = std::pow(10.0, kKwhLogMin + kKwhStep * k);
      lt_.push_back(std::log(T));
      lh_.push_back(std::max(0.0, cooling_function(T, y)));
      lm_.push_back(0.0);
      lmu_.push_back(std::log(mean_molecular_weight(T, x_)));
    }
  } else {
    // H+He interpolated linearly in n_He / n_H between the two bracketing columns (clamped to
    // the table's range); mu from its n_e / n_H.
    std::size_t c = 0;
    while (c + 2 < kWiersmaHelium.size() && y > kWiersmaHelium[c + 1]) ++c;
    const double w =
        std::clamp((y - kWiersmaHelium[c]) / (kWiersmaHelium[c + 1] - kWiersmaHelium[c]), 0.0, 1.0);
    std::istringstream in(kWiersma09Text);
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::array<double, 25> v{};
      std::size_t got = 0;
      while (got < v.size() && row >> v[got]) ++got;
      if (got == 0) continue;
      if (got != v.size())
        throw std::logic_error("data/cooling/wiersma09_cie.txt: a row without 25 columns");
      const double lam = (1 - w) * v[1 + 2 * c] + w * v[3 + 2 * c];
      const double ne = (1 - w) * v[2 + 2 * c] + w * v[4 + 2 * c];
      lt_.push_back(std::log(v[0]));
      lh_.push_back(std::max(0.0, lam));
      lm_.push_back(std::max(0.0, v[15]));
      lmu_.push_back(std::log((1.0 + 4.0 * y) / (1.0 + y + ne)));
    }
  }
  finish();
}

void CoolingTable::finish() {
  const std::size_t n = lt_.size();
  lu_.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    lu_[k] = std::log(1.5 * kBoltzmann / kProtonMass) + lt_[k] - lmu_[k];
  for (std::size_t k = 1; k < n; ++k)
    if (!(lu_[k] > lu_[k - 1]) || !(lt_[k] > lt_[k - 1]))
      throw std::logic_error("cooling table: u(T) is not increasing");
  const std::size_t nb = n - 1;
  ds_.resize(nb);
  beta_.resize(nb);
  uk_.resize(nb);
  ur_.resize(nb);
  g0_.assign(nb, 0.0);
  scale0_.assign(nb, 0.0);
  std::vector<double> need(nb, INFINITY);  // c-time to cross each whole bin (z = 0)
  floor0_.assign(nb, true);
  for (std::size_t k = 0; k < nb; ++k) {
    ds_[k] = lt_[k + 1] - lt_[k];
    beta_[k] = (lu_[k + 1] - lu_[k]) / ds_[k];
    uk_[k] = std::exp(lu_[k]);
    ur_[k] = std::exp(lu_[k + 1] - lu_[k]);
    if (lh_[k] > 0 && lh_[k + 1] > 0) {
      floor0_[k] = false;
      g0_[k] = beta_[k] - std::log(lh_[k + 1] / lh_[k]) / ds_[k];
      scale0_[k] = beta_[k] * uk_[k] / lh_[k];
      need[k] = scale0_[k] * evolution(g0_[k], ds_[k]);
    }
  }
  // The bins between floors form segments; ytop_[k] is the c-time from the top node of node k's
  // segment down to node k (0 at a segment's top: the top node of the grid, or the low node of a
  // floor bin), and seg_bottom_[k] the lowest node gas cooling in bin k can reach (the top node
  // of the highest floor bin below it, or node 0).
  ytop_.assign(n, 0.0);
  for (std::size_t k = nb; k-- > 0;) ytop_[k] = floor0_[k] ? 0.0 : ytop_[k + 1] + need[k];
  seg_bottom_.assign(nb, 0);
  std::uint32_t bottom = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    if (floor0_[k]) bottom = static_cast<std::uint32_t>(k + 1);
    seg_bottom_[k] = bottom;
  }
  // An index over ln u: 8 cells per bin on average.
  const std::size_t cells = 8 * nb;
  ucell0_ = lu_.front();
  ucell_inv_ = static_cast<double>(cells) / (lu_.back() - lu_.front());
  uindex_.resize(cells + 1);
  std::size_t k = 0;
  for (std::size_t c = 0; c <= cells; ++c) {
    const double l = ucell0_ + static_cast<double>(c) / ucell_inv_;
    while (k + 1 < nb && lu_[k + 1] <= l) ++k;
    uindex_[c] = static_cast<std::uint32_t>(k);
  }
}

std::size_t CoolingTable::bin_of_energy(double l) const {
  const double f = (l - ucell0_) * ucell_inv_;
  const std::size_t c = f <= 0 ? 0 : std::min(uindex_.size() - 1, static_cast<std::size_t>(f));
  std::size_t k = uindex_[c];
  const std::size_t nb = lu_.size() - 1;
  while (k + 1 < nb && lu_[k + 1] <= l) ++k;
  while (k > 0 && lu_[k] > l) --k;
  return k;
}

double CoolingTable::node_temperature(std::size_t k) const {
  return std::exp(lt_[k]);
}

std::size_t CoolingTable::bin(double log_t) const {
  const auto it = std::upper_bound(lt_.begin(), lt_.end(), log_t);
  const std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - lt_.begin(), 1));
  return std::min(k, lt_.size() - 1) - 1;
}

double CoolingTable::lambda(double T, double Z) const {
  if (!(T > 0)) return 0.0;
  const double s = std::log(T);
  if (s < lt_.front()) return 0.0;  // below the grid: no cooling (as cool())
  const std::size_t k = bin(s);     // above it: the last bin's power law extended (as cool())
  const double z = Z / zsun_;
  const double a = lambda_node(k, z), b = lambda_node(k + 1, z);
  if (!(a > 0) || !(b > 0)) {
    const double w = (s - lt_[k]) / (lt_[k + 1] - lt_[k]);
    return (1 - w) * a + w * b;
  }
  return a * std::pow(b / a, (s - lt_[k]) / (lt_[k + 1] - lt_[k]));
}

double CoolingTable::mu(double T) const {
  const double s = std::log(T);
  if (s <= lt_.front()) return std::exp(lmu_.front());
  if (s >= lt_.back()) return std::exp(lmu_.back());
  const std::size_t k = bin(s);
  const double w = (s - lt_[k]) / (lt_[k + 1] - lt_[k]);
  return std::exp((1 - w) * lmu_[k] + w * lmu_[k + 1]);
}

double CoolingTable::energy(double T) const {
  if (!(T > 0)) return 0.0;
  return 1.5 * kBoltzmann * T / (mu(T) * kProtonMass);
}

double CoolingTable::temperature(double u) const {
  if (!(u > 0)) return 0.0;
  const double l = std::log(u);
  // Beyond the grid mu is constant: u proportional to T.
  if (l <= lu_.front()) return std::exp(lt_.front() + (l - lu_.front()));
  if (l >= lu_.back()) return std::exp(lt_.back() + (l - lu_.back()));
  const std::size_t k = bin_of_energy(l);
  return std::exp(lt_[k] + (l - lu_[k]) / beta_[k]);
}

// Townsend's exact integration, bin by bin downwards. In bin k, with sigma = ln T - ln T_k,
// u = u_k e^{beta sigma} and Lambda = Lambda_k e^{alpha sigma}; the time to cool from sigma_a
// to sigma_b is (beta u_k / (c Lambda_k)) [E(sigma_a) - E(sigma_b)], E(s) = (e^{g s} - 1) / g,
// g = beta - alpha. The step's budget tau = c dt is spent bin by bin; the bin where it runs out
// is inverted in closed form. Primordial gas (Z = 0) jumps to that bin through the cumulative
// crossing times; with metals each bin's slope is computed as the walk reaches it.
double CoolingTable::cool(double u, double c, double Z, double dt) const {
  if (!(u > 0) || !(c > 0) || !(dt > 0)) return u;
  const double l = std::log(u);
  if (l <= lu_.front()) return u;  // below the grid: no cooling
  const double tau = c * dt;
  std::size_t k;
  double sigma;  // position in bin k
  if (l >= lu_.back()) {
    k = lt_.size() - 2;  // above the grid: the last bin's power laws extended
    sigma = ds_[k] + (l - lu_.back());
  } else {
    k = bin_of_energy(l);
    sigma = (l - lu_[k]) / beta_[k];
  }
  const double z = model_ == Model::Wss09 ? Z / zsun_ : 0.0;  // kwh96 has no metal term
  const double u1 = z > 0 ? walk(k, sigma, tau, z) : walk_primordial(k, sigma, tau);
  return std::min(u, u1);  // never above the start (round-off for a tiny tau)
}

double CoolingTable::walk_primordial(std::size_t k, double sigma, double tau) const {
  if (floor0_[k]) return uk_[k] * std::exp(beta_[k] * std::min(sigma, ds_[k]));
  const double ea = evolution(g0_[k], sigma);
  const double need = scale0_[k] * ea;  // to node k
  if (tau < need) {
    const double sb = evolution_inverse(g0_[k], ea - tau / scale0_[k]);
    return uk_[k] * std::exp(beta_[k] * std::max(0.0, sb));
  }
  // Below node k: the bin j whose crossing exhausts the rest, from the cumulative times of the
  // segment; beyond its lowest node f the gas stops there (a floor, or the grid's first node).
  const double target = ytop_[k] + (tau - need);  // c-time from the segment's top node
  const std::size_t f = seg_bottom_[k];
  if (!(target < ytop_[f])) return uk_[f];
  // ytop_ grows downwards within the segment: the node j in [f, k) with ytop_[j] > target >=
  // ytop_[j + 1].
  std::size_t lo = f, hi = k;  // ytop_[lo] > target >= ytop_[hi]
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (ytop_[mid] > target ? lo : hi) = mid;
  }
  const std::size_t j = lo;  // bin j: from its top node, budget target - ytop_[j + 1]
  const double rest = target - ytop_[j + 1];
  const double sb = evolution_inverse(g0_[j], evolution(g0_[j], ds_[j]) - rest / scale0_[j]);
  return uk_[j] * std::exp(beta_[j] * std::clamp(sb, 0.0, ds_[j]));
}

double CoolingTable::walk(std::size_t k, double sigma, double tau, double z) const {
  double lb = lambda_node(k + 1, z);
  bool inside = true;  // in the first bin (at sigma), else at a bin's top
  for (;;) {
    const double la = lambda_node(k, z);
    if (!(la > 0) || !(lb > 0))  // a floor: the bin's top, or where the gas is inside it
      return uk_[k] * std::exp(beta_[k] * std::min(sigma, ds_[k]));
    const double r = ur_[k] * la / lb;  // e^{g ds}
    const double lr = std::log(r);
    const double g = lr / ds_[k];
    const double scale = beta_[k] * uk_[k] / la;
    const double ea =
        inside ? evolution(g, sigma)
               : (std::abs(lr) < 1e-8 ? ds_[k] * (1.0 + 0.5 * lr) : ds_[k] * (r - 1.0) / lr);
    const double need = scale * ea;  // c times the time to reach T_k
    if (tau < need) {
      const double sb = evolution_inverse(g, ea - tau / scale);
      return uk_[k] * std::exp(beta_[k] * std::max(0.0, sb));
    }
    tau -= need;
    if (k == 0) return uk_[0];
    --k;
    sigma = ds_[k];
    lb = la;
    inside = false;
  }
}

double CoolingTable::cooling_time(double u, double c, double Z) const {
  const double lam = lambda(temperature(u), Z);
  return lam > 0 && c > 0 ? u / (c * lam) : INFINITY;
}

}  // namespace multizoom::cooling
