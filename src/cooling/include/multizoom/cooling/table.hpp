#pragma once
/// A cooling model tabulated once on a grid in temperature: the cooling function Lambda / n_H^2
/// of the hydrogen and helium (and, for wss09, of the metals at solar abundance, scaled by
/// Z / Z_sun), the mean molecular weight mu(T) of the model's ionisation state, the specific
/// energy u(T) = 3 k T / (2 mu m_p) and its inverse, and the exact integration of the cooling
/// law at constant density over a step of any length (Townsend 2009, ApJS 181, 391,
/// generalised to a mu that varies with T): docs/cooling.md. All in cgs.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace multizoom::cooling {

/// The rate sets of the `cooling.model` key.
enum class Model {
  Kwh96,  ///< primordial H and He in CIE, the KWH96 rate formulas (kwh96.hpp)
  Wss09,  ///< Wiersma, Schaye & Smith 2009 CLOUDY CIE table: H+He plus metals * Z / Z_sun
};

/// The text of data/cooling/wiersma09_cie.txt, embedded at build time (wiersma09_data.cpp).
extern const char* const kWiersma09Text;

/// A cooling model on a grid of nodes T_k (log-spaced). Between nodes ln Lambda and ln u are
/// linear in ln T (power laws), which is what the exact integration integrates.
class CoolingTable {
 public:
  /// The model for hydrogen mass fraction X (helium n_He / n_H = (1 - X) / (4 X)) and the solar
  /// metal mass fraction Z_sun of the metal scaling (wss09).
  CoolingTable(Model model, double hydrogen_fraction, double solar_metallicity);

  /// Lambda / n_H^2 [erg cm^3 / s] at temperature T [K] and metal mass fraction Z (>= 0:
  /// net heating in the source table is read as no cooling).
  double lambda(double T, double Z) const;
  /// The mean molecular weight at T [K] (held at the end nodes' values beyond the grid).
  double mu(double T) const;
  /// The specific internal energy [erg / g] at T [K].
  double energy(double T) const;
  /// The temperature [K] of specific energy u [erg / g] (the inverse of energy; 0 for u <= 0).
  double temperature(double u) const;
  /// The specific energy [erg / g] after cooling for dt [s] from u [erg / g] at constant density,
  /// du/dt = -(n_H^2 / rho) Lambda(T(u), Z), with c = n_H^2 / rho [1 / (g cm^3)]. Exact for the
  /// tabulated power laws, whatever dt (no sub-steps): the time to cross each bin is integrated
  /// in closed form. Never heats; stops at the lowest node or where Lambda <= 0 (the floor).
  double cool(double u, double c, double Z, double dt) const;
  /// The cooling time u / |du/dt| [s] at u, c and Z (infinite where Lambda is 0).
  double cooling_time(double u, double c, double Z) const;

  /// The model.
  Model model() const { return model_; }
  /// Hydrogen mass fraction X.
  double hydrogen_fraction() const { return x_; }
  /// The solar metal mass fraction of the metal scaling.
  double solar_metallicity() const { return zsun_; }
  /// Number of nodes.
  std::size_t size() const { return lt_.size(); }
  /// Temperature of node k [K].
  double node_temperature(std::size_t k) const;
  /// Lambda / n_H^2 of node k: hydrogen and helium, and metals at solar abundance.
  double node_lambda_hhe(std::size_t k) const { return lh_[k]; }
  /// The metals-only Lambda / n_H^2 of node k at solar abundance (0 for kwh96).
  double node_lambda_metals(std::size_t k) const { return lm_[k]; }

 private:
  std::size_t bin(double log_t) const;            // k with lt_[k] <= log_t < lt_[k + 1] (clamped)
  std::size_t bin_of_energy(double log_u) const;  // the same in ln u (index table + scan)
  double lambda_node(std::size_t k, double z) const { return lh_[k] + z * lm_[k]; }
  void finish();
  // The walk downwards from bin k at sigma with budget tau; z = Z / Z_sun > 0 (logs per node).
  double walk(std::size_t k, double sigma, double tau, double z) const;
  // The same for z = 0 from the precomputed bins and their cumulative crossing times.
  double walk_primordial(std::size_t k, double sigma, double tau) const;

  Model model_;
  double x_, zsun_;
  std::vector<double> lt_;   // ln T_k
  std::vector<double> lh_;   // Lambda_HHe / n_H^2 at T_k (>= 0)
  std::vector<double> lm_;   // Lambda_metals / n_H^2 at solar abundance (>= 0)
  std::vector<double> lmu_;  // ln mu_k
  std::vector<double> lu_;   // ln u_k
  // Per bin k (nodes k, k + 1): ds = ln T_{k+1} - ln T_k, beta (slope of ln u in ln T), u_k,
  // ur = u_{k+1} / u_k, and for the H+He cooling alone (z = 0): g = beta - alpha (alpha the slope
  // of ln Lambda), the scale beta u_k / Lambda_k, and ytop_[k] the c-time from the top node of
  // k's segment (bins between floors, where Lambda <= 0 at a node) down to node k.
  std::vector<double> ds_, beta_, uk_, ur_, g0_, scale0_, ytop_;
  std::vector<bool> floor0_;               // bin k is a floor at z = 0
  std::vector<std::uint32_t> seg_bottom_;  // the lowest node reachable from bin k at z = 0
  std::vector<std::uint32_t> uindex_;      // ln u cells -> the bin at the cell's start
  double ucell0_ = 0, ucell_inv_ = 0;      // first cell's ln u, cells per unit ln u
};

/// The model of a `cooling.model` name ("kwh96", "wss09"); false when unknown.
bool parse_model(const std::string& name, Model& out);

/// The name of a model.
std::string model_name(Model m);

}  // namespace multizoom::cooling
