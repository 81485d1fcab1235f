#pragma once
/// The `cooling` module: radiative cooling of the warm (SPH) gas at each step's source term, by
/// the exact integration of the chosen model (table.hpp) at the particle's physical density and
/// metallicity, with the energy radiated accumulated into the timeline column E_radiated. Also
/// the conversions between the run's energy variable and temperature that every multiphase
/// module uses (Thermodynamics). docs/cooling.md.
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "multizoom/config/schema.hpp"
#include "multizoom/cooling/table.hpp"
#include "multizoom/module/module.hpp"

namespace multizoom::cooling {

/// Validated parameters of the `cooling` section.
struct Params {
  bool enabled = false;               ///< cooling.enabled
  Model model = Model::Kwh96;         ///< cooling.model
  double hydrogen_fraction = 0.76;    ///< cooling.hydrogen_fraction X
  double solar_metallicity = 0.0129;  ///< cooling.solar_metallicity (wss09's metal scaling)
};

/// The `cooling` section.
config::Schema schema();

/// Reads a validated `cooling` section (absent: the defaults, disabled). InputError naming
/// cooling.model when the model is unknown (with the closest name suggested).
Params parse(const YAML::Node& section, const std::string& origin);

/// Temperatures and densities of the run's particles in cgs: the run's energy variable (u, or
/// the entropic u~ of comoving runs) to and from temperature with the model's mu(T), and the
/// physical hydrogen density. Needs physical units.
class Thermodynamics {
 public:
  /// For the run's units, gamma and cosmology, with the cooling section's model.
  Thermodynamics(const module::Frame& frame, const Params& prm);
  /// The table.
  const CoolingTable& table() const { return table_; }
  /// The conversion factors of one scale factor a (1 outside comoving runs), computed once per
  /// step for the per-particle conversions below.
  struct Epoch {
    double to_physical = 1.0;  ///< u = u~ to_physical (a^(-3 (gamma - 1)))
    double to_entropic = 1.0;  ///< u~ = u to_entropic (a^(3 (gamma - 1)))
    double a3 = 1.0;           ///< a^3 (physical density = rho / a^3)
  };
  /// The factors at scale factor a.
  Epoch epoch(double a) const;
  /// Physical specific energy [erg / g] of the run variable u.
  double energy_cgs(double u, const Epoch& ep) const { return u * ep.to_physical * u_cgs_; }
  /// The run variable of the physical specific energy e [erg / g].
  double run_energy(double e, const Epoch& ep) const { return e / u_cgs_ * ep.to_entropic; }
  /// Temperature [K] of the run variable u.
  double temperature(double u, const Epoch& ep) const {
    return table_.temperature(energy_cgs(u, ep));
  }
  /// n_H^2 / rho [1 / (g cm^3)] of internal (comoving) density rho.
  double cooling_coefficient(double rho, const Epoch& ep) const;
  /// Physical specific energy [erg / g] of the run variable u at scale factor a.
  double energy_cgs(double u, double a) const { return energy_cgs(u, epoch(a)); }
  /// The run variable of the physical specific energy e [erg / g] at scale factor a.
  double run_energy(double e, double a) const { return run_energy(e, epoch(a)); }
  /// Temperature [K] of the run variable u at scale factor a.
  double temperature(double u, double a) const { return temperature(u, epoch(a)); }
  /// The run variable of temperature T [K] at scale factor a.
  double run_energy_of_temperature(double T, double a) const {
    return run_energy(table_.energy(T), a);
  }
  /// Seconds per internal time unit.
  double seconds() const { return t_s_; }

 private:
  CoolingTable table_;
  double u_cgs_, rho_cgs_, t_s_, gamma_;
  bool comoving_;
};

/// The cooling module when cooling.enabled (else null). InputError (exit 2) naming the section
/// when the units are not physical.
std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p);

}  // namespace multizoom::cooling
