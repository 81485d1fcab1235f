#pragma once
/// Primordial (H and He) cooling in collisional ionisation equilibrium with the rate set of Katz,
/// Weinberg & Hernquist 1996 (ApJS 105, 19; their Tables 1 and 2, themselves from Cen 1992,
/// Black 1981 and others): the recombination and collisional-ionisation coefficients, the
/// equilibrium abundances, the cooling function Lambda / n_H^2 and the mean molecular weight, and
/// the temperature of a specific internal energy with that weight. No ionising background
/// (collisional equilibrium): the abundances then depend on T only. All in cgs.
#include <array>

namespace multizoom::cooling {

/// Boltzmann's constant [erg / K] (CODATA 2018, exact).
inline constexpr double kBoltzmann = 1.380649e-16;
/// Proton mass [g] (CODATA 2018).
inline constexpr double kProtonMass = 1.67262192369e-24;

/// The rate coefficients at one temperature [cm^3 / s] (KWH96 Table 2).
struct Rates {
  double alpha_hp = 0;    ///< H+ radiative recombination
  double alpha_hep = 0;   ///< He+ radiative recombination
  double alpha_d = 0;     ///< He+ dielectronic recombination
  double alpha_hepp = 0;  ///< He++ radiative recombination
  double gamma_h0 = 0;    ///< H0 collisional ionisation by electrons
  double gamma_he0 = 0;   ///< He0 collisional ionisation
  double gamma_hep = 0;   ///< He+ collisional ionisation
};

/// KWH96's rate coefficients at temperature T [K].
Rates rates(double T);

/// Abundances per hydrogen nucleus (n_X / n_H).
struct Abundances {
  double h0 = 0, hp = 0;              ///< neutral and ionised hydrogen (h0 + hp = 1)
  double he0 = 0, hep = 0, hepp = 0;  ///< helium states (sum: y = n_He / n_H)
  double e = 0;                       ///< free electrons
};

/// The helium abundance by number y = n_He / n_H of a hydrogen mass fraction X: (1 - X) / (4 X).
double helium_ratio(double hydrogen_fraction);

/// Collisional ionisation equilibrium at temperature T [K] for y = n_He / n_H: each ion's
/// ionisation balances the next one's recombination (electron density cancels).
Abundances equilibrium(double T, double y);

/// The cooling function Lambda / n_H^2 [erg cm^3 / s] of gas at temperature T [K] in collisional
/// equilibrium (KWH96 Table 1: collisional excitation of H0 and He+, collisional ionisation of
/// H0, He0, He+, recombination to H0, He+, He++ and dielectronic recombination of He+, free-free
/// emission with KWH96's Gaunt factor); no Compton term (no radiation background).
double cooling_function(double T, double y);

/// The per-process terms of cooling_function (the same units), in the order of its description.
std::array<double, 10> cooling_terms(double T, double y);

/// The mean molecular weight (mean particle mass over m_p) of gas of hydrogen mass fraction X at
/// temperature T in collisional equilibrium: (1 + 4 y) / (1 + y + n_e / n_H).
double mean_molecular_weight(double T, double hydrogen_fraction);

/// The specific internal energy [erg / g] of a monatomic gas at temperature T [K]:
/// u = 3 k T / (2 mu(T) m_p).
double specific_energy(double T, double hydrogen_fraction);

/// The temperature [K] of specific energy u [erg / g] with the equilibrium mu(T) (bisection in
/// log T on the monotonic u(T), to a relative 1e-12; 0 for u <= 0, clamped to [1, 1e10] K).
double temperature(double u, double hydrogen_fraction);

}  // namespace multizoom::cooling
