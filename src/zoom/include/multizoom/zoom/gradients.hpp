#pragma once
/// SPH gradients of density and internal energy at chosen gas particles, with the linear
/// correction that makes them exact for linear fields on any particle distribution:
///   g_i = sum_j V_j (A_j - A_i) grad_i W(r_ij, H_i),  B_i = sum_j V_j grad_i W (r_j - r_i)^T,
///   grad A_i = B_i^-1 g_i  (V_j = m_j / rho_j; the plain sum g_i when B_i is singular).
#include <cstddef>
#include <vector>

#include "multizoom/core/particles.hpp"
#include "multizoom/octree/neighbours.hpp"
#include "multizoom/sph/kernel.hpp"

namespace multizoom::zoom {

/// Gradients of rho and u (6 values per target, grad rho then grad u) at the gas particles
/// `targets` of p (indices), summing over the gas particles `sources` of p (indices; they must
/// include every neighbour within the targets' H). OpenMP over targets.
std::vector<double> sph_gradients(const Particles& p, const std::vector<std::size_t>& targets,
                                  const std::vector<std::size_t>& sources, const Periodicity& per,
                                  sph::KernelType kernel);

}  // namespace multizoom::zoom
