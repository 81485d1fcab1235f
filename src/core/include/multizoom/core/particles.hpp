#pragma once
/// Structure-of-arrays particle storage. One flat set of arrays holds every species; the `type`
/// array gives the GADGET particle type of each particle (0 gas, 1 dark matter, 4 stars). Every
/// array is declared once more in the field table (multizoom/core/fields.hpp), which generic code
/// iterates over: a new array is a member here and a line there.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace multizoom {

/// GADGET particle types used by multizoom.
enum class Species : std::uint8_t { Gas = 0, DarkMatter = 1, Stars = 4 };

/// Number of GADGET particle types in file headers.
inline constexpr int kNumTypes = 6;

/// Particle state as structure of arrays; all arrays always have size().
struct Particles {
  std::vector<double> x, y, z;        ///< positions (internal length units)
  std::vector<double> vx, vy, vz;     ///< velocities (internal velocity units)
  std::vector<double> ax, ay, az;     ///< gravitational accelerations of the last force computation
  std::vector<double> pot;            ///< gravitational potential of the last force computation
  std::vector<double> mass;           ///< masses (internal mass units)
  std::vector<double> u;              ///< gas: internal energy per unit mass (0 for other species)
  std::vector<double> rho;            ///< gas: density (0 until computed, or as read)
  std::vector<double> hsml;           ///< gas: smoothing length (0 until computed, or as read)
  std::vector<double> hax, hay, haz;  ///< gas: hydrodynamic accelerations of the last computation
  std::vector<double> dudt;           ///< gas: du/dt of the last hydrodynamic computation
  std::vector<std::uint64_t> id;      ///< unique particle IDs
  std::vector<std::uint64_t> parent_id;  ///< ID of the particle this one was split from (0: none)
  std::vector<std::uint8_t> type;        ///< GADGET particle type (Species)
  std::vector<std::uint8_t> phase;       ///< gas phase: 0 warm, 1 cold (0 for other species)
  std::vector<double> metallicity;       ///< gas and stars: metal mass fraction Z
  std::vector<double> temperature;       ///< gas: temperature [K] (derived from u by the multiphase
                                         ///< model at each snapshot; 0 without it)

  /// Number of particles.
  std::size_t size() const { return x.size(); }
  /// Resizes every array to n (new entries zero).
  void resize(std::size_t n);
  /// Appends one particle with zero acceleration and potential.
  void push_back(std::uint8_t t, std::uint64_t ident, double m, std::array<double, 3> pos,
                 std::array<double, 3> vel);
  /// Reorders every array so that new index i holds old index perm[i] (perm is a permutation).
  void permute(std::span<const std::size_t> perm);
  /// Count of particles of each GADGET type.
  std::array<std::uint64_t, kNumTypes> count_by_type() const;
};

/// Totals of a particle set: energies use the potential stored in the particles.
struct Diagnostics {
  double e_kin = 0, e_pot = 0,
         e_therm = 0;                ///< kinetic, potential (1/2 sum m phi), thermal (sum m u)
  std::array<double, 3> momentum{};  ///< total momentum
  double abs_momentum = 0;           ///< sum of m |v|, the scale for momentum errors
  double e_total() const { return e_kin + e_pot + e_therm; }  ///< total energy
};

/// Computes energies and momentum of the particle set (OpenMP reduction, fixed order per thread
/// count so the result is deterministic).
Diagnostics diagnostics(const Particles& p);

}  // namespace multizoom
