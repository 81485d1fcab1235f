#pragma once
/// SPH accelerations and internal-energy rates in the paper's form (Hernquist & Katz 1989;
/// Monaghan 1992): for gas pairs closer than H_ij = (H_i + H_j) / 2 (arithmetic mean),
///   dv_i/dt = - sum_j m_j (P_i / rho_i^2 + P_j / rho_j^2 + Pi_ij) grad_i W(r_ij, H_ij)
///   du_i/dt = 1/2 sum_j m_j (P_i / rho_i^2 + P_j / rho_j^2 + Pi_ij) v_ij . grad_i W(r_ij, H_ij)
/// with P = (gamma - 1) rho u, c = sqrt(gamma P / rho), and Monaghan's viscosity for approaching
/// pairs (v_ij . r_ij < 0): Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij,
/// mu_ij = h_ij v_ij . r_ij / (r_ij^2 + 0.01 h_ij^2), h_ij = H_ij / 2 (Monaghan's h of the M4
/// kernel), c_ij and rho_ij arithmetic means. Pair terms are exactly antisymmetric, so total
/// momentum is conserved to rounding and the total energy rate sum m (v . a + du/dt) vanishes.
///
/// With EnergyEquation::Asymmetric the energy equation is Monaghan's (1992) other form,
///   du_i/dt = sum_j m_j (P_i / rho_i^2 + Pi_ij / 2) v_ij . grad_i W(r_ij, H_ij),
/// which conserves the total energy as well and keeps du_i/dt proportional to u_i apart from the
/// viscous heating (>= 0), so u cannot be driven below zero; the symmetric form can cool a cold
/// particle next to a hot one at the rate of the hot one's pressure (a blast wave), and the run
/// loop's clamp of u at 0 then creates energy.
///
/// Options beyond the paper (off by default): the Balsara (1995) switch multiplies Pi_ij by
/// (f_i + f_j) / 2, f = |div v| / (|div v| + |curl v| + 1e-4 c / h), h = H / 2. Each particle's
/// signal velocity v_sig,i = max_j (c_i + c_j - 3 min(0, v_ij . r_ij / r_ij)) (Monaghan 1997,
/// Springel 2005) gives its Courant time step C H_i / v_sig,i.
///
/// Comoving runs (ForceParams::comoving, docs/cosmology.md): positions, densities and smoothing
/// lengths are comoving, the velocities are the momenta p = a^2 dx/dt and u is the entropic energy
/// u~ = a^(3 (gamma - 1)) u. The pressure terms are the equations above in these variables; the
/// viscosity sees the physical approach speed through v_ij . r_ij -> p_ij . x_ij + a^2 H |x_ij|^2
/// (the Hubble flow) and mu_ij -> fac_mu mu_ij, fac_mu = a^(3 (gamma - 1) / 2) / a, which makes
/// Pi_ij = a^(3 gamma - 6) times the physical viscosity; its heating term uses the same Hubble-flow
/// v_ij . r_ij. The results are then f_SPH (dp/dt = a^(-3 (gamma - 1)) f_SPH, the hydro kick) and
/// (du~/dt)_SPH (du~/dt = a^-2 (du~/dt)_SPH, the drift factor).
///
/// Ghosts (gas particles that are not evolved) are neighbours like any gas particle, with their
/// imposed rho, hsml and u (f = 1 for the Balsara switch); they get no accelerations themselves,
/// so a ghost wall exerts a net force on the gas (momentum is conserved only without ghosts).
#include <cmath>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/octree/neighbours.hpp"
#include "multizoom/sph/kernel.hpp"

namespace multizoom::sph {

/// Which internal-energy equation (see above).
enum class EnergyEquation { Symmetric, Asymmetric };

/// The comoving factors of the force loop at one scale factor (see above); the default is the
/// ordinary, non-comoving scheme (and takes the same code path as before they existed).
struct ComovingFactors {
  bool enabled = false;    ///< comoving variables
  double hubble_a2 = 0.0;  ///< a^2 H(a): the Hubble flow's p_ij . x_ij is a^2 H |x_ij|^2
  double fac_mu = 1.0;     ///< a^(3 (gamma - 1) / 2) / a: mu in the units of the entropic c~
};

/// The comoving factors at scale factor a with Hubble rate H(a) (internal units) and gamma.
ComovingFactors comoving_factors(double a, double hubble, double gamma);

/// Parameters of the force loop.
struct ForceParams {
  KernelType kernel = KernelType::CubicSpline;         ///< smoothing kernel (as for the densities)
  double gamma = 5.0 / 3.0;                            ///< adiabatic index
  double alpha = 1.0;                                  ///< viscosity alpha (paper: 1)
  double beta = 2.0;                                   ///< viscosity beta (paper: 2)
  bool balsara = false;                                ///< Balsara switch on the viscosity
  EnergyEquation energy = EnergyEquation::Asymmetric;  ///< form of du/dt (config default)
  ComovingFactors comoving;                            ///< comoving runs (default: off)
};

/// What the force loop measured besides the forces.
struct ForceStats {
  double min_H_over_vsig = INFINITY;  ///< min over gas of H_i / v_sig,i (the Courant step / C)
};

struct VelocityGradients;

/// Hydrodynamic accelerations (written to hax, hay, haz) and du/dt (dudt) of every gas particle,
/// from p.rho and p.hsml of the density loop, with `ghosts` as further neighbours. Arrays are
/// indexed like p and sized p.size(); other species get zeros. `grad` (from compute_density) is
/// needed when prm.balsara is set. OpenMP over particles; independent of the thread count.
ForceStats compute_forces(const Particles& p, const Particles& ghosts, const Periodicity& per,
                          const ForceParams& prm, const VelocityGradients* grad,
                          std::vector<double>& hax, std::vector<double>& hay,
                          std::vector<double>& haz, std::vector<double>& dudt);

/// The same without ghosts and without the Balsara switch's gradients.
ForceStats compute_forces(const Particles& p, const Periodicity& per, const ForceParams& prm,
                          std::vector<double>& hax, std::vector<double>& hay,
                          std::vector<double>& haz, std::vector<double>& dudt);

}  // namespace multizoom::sph
