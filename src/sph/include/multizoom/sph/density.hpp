#pragma once
/// SPH densities and smoothing lengths: for every gas particle the support radius H is adapted so
/// that the kernel-weighted neighbour number N(H) = (4 pi / 3) H^3 sum_j W(r_ij, H) (self
/// included) equals the target (default 25, the paper's), by a bracketed Newton-bisection that
/// always terminates; then rho_i = sum_j m_j W(r_ij, H_i). Neighbours come from an octree range
/// query with minimum images in periodic boxes (which need not be cubes).
#include <array>
#include <cstddef>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/octree/neighbours.hpp"
#include "multizoom/sph/kernel.hpp"

namespace multizoom::sph {

/// A view of the velocities and internal energies SPH reads for the particles of a set, indexed
/// as the set (the run passes its half-step prediction; null pointers: the set's own arrays).
struct Kinematics {
  const double* vx = nullptr;  ///< velocity x
  const double* vy = nullptr;  ///< velocity y
  const double* vz = nullptr;  ///< velocity z
  const double* u = nullptr;   ///< internal energy per unit mass
};

/// Parameters of the density loop.
struct DensityParams {
  KernelType kernel = KernelType::CubicSpline;  ///< smoothing kernel
  double neighbours = 25.0;                     ///< target kernel-weighted neighbour number
  double tolerance = 1e-4;                      ///< |N(H) / target - 1| accepted
  int max_iterations = 60;                      ///< bound on the iterations per particle
};

/// What the density loop did.
struct DensityStats {
  int max_iterations_used = 0;         ///< most iterations any particle needed
  double mean_iterations = 0;          ///< iterations per particle (kernel sums evaluated)
  std::size_t not_converged = 0;       ///< particles left at max_iterations (H of the last bracket)
  double mean_neighbours = 0;          ///< mean number of neighbours inside H (unweighted count)
  std::size_t per_target_queries = 0;  ///< targets iterated by tree queries, not a group list
  std::size_t widened_lists = 0;  ///< targets whose H outgrew their own pair list (redone on the
                                  ///< group's)
};

/// SPH estimates of the velocity divergence and the magnitude of the curl of every particle
/// (indexed like p; zero for other species):
///   rho_i div v_i = - sum_j m_j v_ij . grad_i W(r_ij, H_i),
///   rho_i curl v_i = sum_j m_j v_ij x grad_i W(r_ij, H_i),  v_ij = v_i - v_j,
/// with the particle's own H_i (Monaghan 1992); the Balsara switch needs them.
struct VelocityGradients {
  std::vector<double> div;   ///< div v
  std::vector<double> curl;  ///< |curl v|
};

/// Computes p.hsml (support radius H) and p.rho for every gas particle (type 0), summing over all
/// gas particles and the ghosts. Ghosts (gas particles that are not evolved: boundary conditions
/// imposed from outside) enter the sums as neighbours with their masses; their own hsml and rho
/// are imposed and left as they are. H on entry is the starting guess where positive. `per` gives
/// the periodic sides (H must stay below half of each periodic side). With `grad`, also the
/// velocity divergence and curl at the converged H. OpenMP over particles; the result does not
/// depend on the thread count.
DensityStats compute_density(Particles& p, const Particles& ghosts, const Periodicity& per,
                             const DensityParams& prm, VelocityGradients* grad = nullptr);

/// The same without ghosts.
inline DensityStats compute_density(Particles& p, const Periodicity& per,
                                    const DensityParams& prm) {
  return compute_density(p, Particles{}, per, prm);
}

/// Brute-force reference: rho at particle i for a given H (all pairs, minimum images).
double brute_density(const Particles& p, const Periodicity& per, KernelType k, std::size_t i,
                     double H);

}  // namespace multizoom::sph
