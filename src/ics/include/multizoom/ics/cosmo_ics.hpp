#pragma once
/// Cosmological initial conditions by the Zel'dovich approximation: dark matter on the n^3 grid
/// (cell centres) and, optionally, gas on the grid shifted by half a cell (its displacement taken
/// exactly between the grid points), moved by D(a) psi(q) with psi the displacement of a Gaussian
/// realisation of the z = 0 linear spectrum (power law or table, normalised to sigma_8), and given
/// the growing-mode peculiar velocity v = a H(a) f(a) D(a) psi. Velocities are written in GADGET's
/// snapshot convention v / sqrt(a). Masses: (omega_m - omega_b) and omega_b of the critical
/// density per grid cell (all matter as dark matter without gas).
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/particles.hpp"
#include "multizoom/core/units.hpp"
#include "multizoom/cosmology/params.hpp"
#include "multizoom/ics/multilevel.hpp"

namespace multizoom::ics {

/// Parameters of `multizoom ic cosmo` (section `cosmo_ics`).
struct CosmoIcParams {
  int n = 32;                  ///< particles per side (per species)
  double box = 20.0;           ///< comoving side in internal length units
  double spectral_index = -2;  ///< P ~ k^n when no table is given (paper: -2)
  std::string table;           ///< (k, P) table file, k in 1 / internal length; empty: power law
  double sigma_8 = 0.8;        ///< sigma at R_8 at z = 0
  double r_8 = 8.0;            ///< R_8 in internal length units (8 Mpc/h in GADGET units)
  std::uint64_t seed = 1;      ///< white-noise seed
  bool gas = true;             ///< add the gas species (paper: half of the particles)
  double temperature = 1000;   ///< gas temperature at z_begin in K
  double mu = 1.22;            ///< mean molecular weight (neutral primordial gas)
  double gamma = 5.0 / 3.0;    ///< adiabatic index for u = k T / ((gamma - 1) mu m_p)
  std::string parent;          ///< IC file of the previous zoom level (empty: level 1)
  std::array<double, 3> center{};  ///< centre of this level's sub-box (with `parent`)
  bool store_displacement = true;  ///< write /Displacement/Grid for a next level
  std::string origin;              ///< the configuration file, for messages
  int lpt = 1;                     ///< 1: Zel'dovich, 2: second-order (2LPT; level 1 only)
  std::string glass;               ///< glass tile file (empty: particles on the grid)
  int glass_tiles = 1;             ///< tiles per side of the box
  /// The tile's particle positions in units of its side ([0, 1)^3), filled by the caller.
  std::vector<std::array<double, 3>> glass_points;
};

/// The `cosmo_ics` section.
config::Section cosmo_ics_schema();

/// Reads a validated `cosmo_ics` section; a relative table path is resolved against `base_dir`.
CosmoIcParams parse_cosmo_ics(const YAML::Node& s, const std::string& origin,
                              const std::string& base_dir);

/// GADGET's cosmological unit system: Mpc/h, 1e10 Msun/h, km/s (G = 43.0 there, H0 = 100).
Units gadget_cosmological_units(double h);

/// The particles (dark matter type 1 with IDs 1..n^3, gas type 0 with IDs n^3 + 1..) at
/// a = 1 / (1 + z_begin), for the cosmology `c` in the unit system `units`. Without `parent`
/// this is level 1 (the periodic box); with it, the next zoom level in the sub-box centred on
/// p.center (multilevel.hpp), positions in the top-level frame wrapped into [0, box). `grid`,
/// when set, receives the level's storage grid (the displacement a next level reads).
Particles make_cosmo_ics(const CosmoIcParams& p, const cosmology::Params& c, const Units& units,
                         const DisplacementGrid* parent = nullptr,
                         DisplacementGrid* grid = nullptr);

}  // namespace multizoom::ics
