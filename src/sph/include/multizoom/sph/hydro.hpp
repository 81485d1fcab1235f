#pragma once
/// The `hydro` section of a run and one hydrodynamic evaluation (densities, then forces and du/dt)
/// of the gas particles, as the run loop calls it.
#include <yaml-cpp/yaml.h>

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "multizoom/config/schema.hpp"
#include "multizoom/core/scratch.hpp"
#include "multizoom/sph/density.hpp"
#include "multizoom/sph/forces.hpp"

namespace multizoom::sph {

/// Validated parameters of the `hydro` section.
struct HydroParams {
  bool enabled = true;    ///< SPH on gas particles (ignored when there is no gas)
  DensityParams density;  ///< kernel, neighbours, tolerance, max_iterations
  ForceParams forces;     ///< kernel, gamma, alpha, beta
};

/// The `hydro` section of the configuration schema.
config::Section schema();

/// Reads a validated `hydro` section. Throws InputError naming the key on a bad kernel name.
HydroParams parse(const YAML::Node& section, const std::string& origin);

/// The section's parameters as snapshot /Parameters numbers (GADGET's names: Gamma, DesNumNgb,
/// ArtViscAlpha, ArtViscBeta).
std::vector<std::pair<std::string, double>> header_numbers(const HydroParams& h);

/// The section's parameters as snapshot /Parameters strings (SPHKernel and the smoothing-length
/// convention).
std::vector<std::pair<std::string, std::string>> header_strings(const HydroParams& h);

/// What one hydrodynamic evaluation measured.
struct HydroStats {
  DensityStats density;  ///< the smoothing-length iteration
  ForceStats forces;     ///< the force loop (signal velocities)
};

struct GasTree;  // src/sph/gas_tree.hpp

/// Scratch arrays kept between evaluations (no reallocation once warm).
struct HydroWorkspace {
  VelocityGradients grad;         ///< div v and |curl v| (filled when the Balsara switch is on)
  Scratch force_state;            ///< the force loop's per-particle state (64 bytes per particle)
  std::unique_ptr<GasTree> tree;  ///< the gas tree, rebuilt in place at each evaluation

  /// An empty workspace.
  HydroWorkspace();
  /// Frees the workspace.
  ~HydroWorkspace();
  /// Moves a workspace.
  HydroWorkspace(HydroWorkspace&&) noexcept;
  /// Moves a workspace.
  HydroWorkspace& operator=(HydroWorkspace&&) noexcept;
};

/// Densities, smoothing lengths, accelerations p.hax/hay/haz and p.dudt of every gas particle,
/// with `ghosts` (not evolved, state imposed) taking part in the neighbour sums.
HydroStats hydro_step(Particles& p, const Particles& ghosts, const Periodicity& per,
                      const HydroParams& prm, HydroWorkspace& ws);

/// The same on an active set: `members` (indices into p, increasing; gas particles) are the SPH
/// particles, both neighbours and targets; the others of p keep zero hydro accelerations. Their
/// velocities and energies are read through `kin` (empty: p's own arrays; the run passes its
/// predicted ones). `h_over_vsig` (size p.size(), or empty) receives H_i / v_sig,i of each member.
HydroStats hydro_step(Particles& p, std::span<const std::size_t> members, const Particles& ghosts,
                      const Periodicity& per, const HydroParams& prm, HydroWorkspace& ws,
                      const Kinematics& kin, std::span<double> h_over_vsig = {});

/// The same without ghosts.
HydroStats hydro_step(Particles& p, const Periodicity& per, const HydroParams& prm);

/// Densities and smoothing lengths alone of the particles `members` of p (indices, increasing;
/// any type), summing over the members only (the kernel density of a phase: the cold gas of the
/// multiphase model). The same loop as compute_density; the workspace's tree is reused.
DensityStats density_of(Particles& p, std::span<const std::size_t> members, const Periodicity& per,
                        const DensityParams& prm, HydroWorkspace& ws);

}  // namespace multizoom::sph
