#pragma once
/// Gaussian random fields and Zel'dovich displacements on a periodic grid (FFTW3). A white-noise
/// field (one standard normal deviate per cell, in cell order from a seeded generator, so a seed
/// fixes the field for any thread count) is transformed, multiplied by sqrt(P(k) n^3 / V) and
/// transformed back to the density contrast delta(x), or to the displacement
/// psi_k = i k / k^2 delta_k (so that div psi = -delta, the Zel'dovich approximation
/// x = q + psi(q)). Modes on the Nyquist planes and k = 0 are set to zero.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace multizoom::ics {

/// A field on an n^3 grid (row-major: index (i n + j) n + k, cell centres at (i + 1/2) L / n).
using Grid = std::vector<double>;

/// The k-space amplitudes of one realisation, filtered by sqrt(P(k) n^3 / V) (r2c layout).
struct GaussianField {
  int n = 0;                                 ///< grid cells per side
  double box = 0;                            ///< side L
  std::vector<std::array<double, 2>> modes;  ///< delta_k, n * n * (n / 2 + 1) complex values
};

/// A realisation of the Gaussian field with power spectrum `power` (P(k), k in 1 / box units) on
/// an n^3 grid over a cube of side `box`, from the white noise of `seed`. Modes whose largest
/// component max(|k_x|, |k_y|, |k_z|) is below `exclude_below` are zeroed (the band a coarser
/// parent level already holds, for multi-level ICs); the other modes are those of the unfiltered
/// realisation.
GaussianField gaussian_field(int n, double box, const std::function<double(double)>& power,
                             std::uint64_t seed, double exclude_below = 0.0);

/// The density contrast delta(x) of a realisation.
Grid density(const GaussianField& f);

/// The Zel'dovich displacement psi(x) of a realisation, one grid per axis, at the grid points
/// shifted by `shift` cells along every axis (exactly, by the phase e^{i k . shift dx}: e.g. -0.5
/// for the cell corners, where a second species sits between the first one's points). With
/// `factor` > 1 the band-limited field is evaluated exactly (zero padding) on the (factor n)^3
/// grid of points (j / factor + 1/2 + shift) dx, j = 0 .. factor n - 1.
std::array<Grid, 3> displacement(const GaussianField& f, double shift = 0.0, int factor = 1);

/// Second-order Lagrangian perturbation theory: the field whose displacement() is psi2 =
/// grad phi2 with lap phi2 = sum_{i<j} (phi_,ii phi_,jj - phi_,ij^2), phi the first-order
/// potential (psi1 = -grad phi, lap phi = delta). The products are formed on the (2n)^3 grid
/// (no aliasing of the band below the n-grid Nyquist) and the result is band-limited like `f`.
/// Positions then are x = q + D1 psi1 + D2 psi2 with D2 = -3/7 D1^2 Omega_m^(-1/143).
GaussianField second_order_source(const GaussianField& f);

}  // namespace multizoom::ics
