#include "multizoom/cooling/kwh96.hpp"

#include <cmath>

namespace multizoom::cooling {

namespace {

// (1 + sqrt(T / 1e5))^-1, the high-temperature correction of the collisional rates (Cen 1992).
double cen_factor(double T) {
  return 1.0 / (1.0 + std::sqrt(T / 1e5));
}

// T^-0.5 (T / 1e3)^-0.2 (1 + (T / 1e6)^0.7)^-1, the shape of the hydrogenic recombination fits.
double recombination_shape(double T) {
  return 1.0 / std::sqrt(T) * std::pow(T / 1e3, -0.2) / (1.0 + std::pow(T / 1e6, 0.7));
}

}  // namespace

Rates rates(double T) {
  Rates r;
  r.alpha_hp = 8.40e-11 * recombination_shape(T);
  r.alpha_hep = 1.50e-10 * std::pow(T, -0.6353);
  r.alpha_d =
      1.90e-3 * std::pow(T, -1.5) * std::exp(-470000.0 / T) * (1.0 + 0.3 * std::exp(-94000.0 / T));
  r.alpha_hepp = 3.36e-10 * recombination_shape(T);
  const double s = std::sqrt(T) * cen_factor(T);
  r.gamma_h0 = 5.85e-11 * s * std::exp(-157809.1 / T);
  r.gamma_he0 = 2.38e-11 * s * std::exp(-285335.4 / T);
  r.gamma_hep = 5.68e-12 * s * std::exp(-631515.0 / T);
  return r;
}

double helium_ratio(double hydrogen_fraction) {
  return (1.0 - hydrogen_fraction) / (4.0 * hydrogen_fraction);
}

Abundances equilibrium(double T, double y) {
  const Rates r = rates(T);
  Abundances a;
  // n_H0 Gamma_H0 = n_H+ alpha_H+ (both times n_e).
  a.h0 = r.alpha_hp / (r.alpha_hp + r.gamma_h0);
  a.hp = 1.0 - a.h0;
  // n_He0 Gamma_He0 = n_He+ (alpha_He+ + alpha_d), n_He+ Gamma_He+ = n_He++ alpha_He++.
  const double f1 = r.gamma_he0 / (r.alpha_hep + r.alpha_d);  // n_He+ / n_He0
  const double f2 = r.gamma_hep / r.alpha_hepp;               // n_He++ / n_He+
  // Normalised from the most abundant state, so that no ratio overflows at either end.
  double w0 = 1.0, w1 = f1, w2 = f1 * f2;
  if (f1 > 1.0) {
    w0 = 1.0 / f1;
    w1 = 1.0;
    w2 = f2;
    if (f2 > 1.0) {
      w0 = 1.0 / (f1 * f2);
      w1 = 1.0 / f2;
      w2 = 1.0;
    }
  }
  const double norm = y / (w0 + w1 + w2);
  a.he0 = w0 * norm;
  a.hep = w1 * norm;
  a.hepp = w2 * norm;
  a.e = a.hp + a.hep + 2.0 * a.hepp;
  return a;
}

std::array<double, 10> cooling_terms(double T, double y) {
  const Abundances a = equilibrium(T, y);
  const double c = cen_factor(T);
  const double ne = a.e;
  std::array<double, 10> t{};
  // Collisional excitation of H0 and He+.
  t[0] = 7.50e-19 * std::exp(-118348.0 / T) * c * ne * a.h0;
  t[1] = 5.54e-17 * std::pow(T, -0.397) * std::exp(-473638.0 / T) * c * ne * a.hep;
  // Collisional ionisation of H0, He0, He+ (the ionisation energies times the rates).
  t[2] = 1.27e-21 * std::sqrt(T) * std::exp(-157809.1 / T) * c * ne * a.h0;
  t[3] = 9.38e-22 * std::sqrt(T) * std::exp(-285335.4 / T) * c * ne * a.he0;
  t[4] = 4.95e-22 * std::sqrt(T) * std::exp(-631515.0 / T) * c * ne * a.hep;
  // Recombination to H0, He+ and He++, and the dielectronic recombination of He+.
  t[5] = 8.70e-27 * std::sqrt(T) * std::pow(T / 1e3, -0.2) / (1.0 + std::pow(T / 1e6, 0.7)) * ne *
         a.hp;
  t[6] = 1.55e-26 * std::pow(T, 0.3647) * ne * a.hep;
  t[7] = 3.48e-26 * std::sqrt(T) * std::pow(T / 1e3, -0.2) / (1.0 + std::pow(T / 1e6, 0.7)) * ne *
         a.hepp;
  t[8] = 1.24e-13 * std::pow(T, -1.5) * std::exp(-470000.0 / T) *
         (1.0 + 0.3 * std::exp(-94000.0 / T)) * ne * a.hep;
  // Free-free emission with KWH96's Gaunt factor.
  const double lt = std::log10(T);
  const double gff = 1.1 + 0.34 * std::exp(-(5.5 - lt) * (5.5 - lt) / 3.0);
  t[9] = 1.42e-27 * gff * std::sqrt(T) * (a.hp + a.hep + 4.0 * a.hepp) * ne;
  return t;
}

double cooling_function(double T, double y) {
  double s = 0.0;
  for (double v : cooling_terms(T, y)) s += v;
  return s;
}

double mean_molecular_weight(double T, double hydrogen_fraction) {
  const double y = helium_ratio(hydrogen_fraction);
  const Abundances a = equilibrium(T, y);
  return (1.0 + 4.0 * y) / (1.0 + y + a.e);
}

double specific_energy(double T, double hydrogen_fraction) {
  return 1.5 * kBoltzmann * T / (mean_molecular_weight(T, hydrogen_fraction) * kProtonMass);
}

double temperature(double u, double hydrogen_fraction) {
  if (!(u > 0)) return 0.0;
  double lo = 0.0, hi = 10.0;  // log10 T
  if (u <= specific_energy(1.0, hydrogen_fraction)) return 1.0;
  if (u >= specific_energy(1e10, hydrogen_fraction)) return 1e10;
  while (hi - lo > 1e-13) {
    const double mid = 0.5 * (lo + hi);
    (specific_energy(std::pow(10.0, mid), hydrogen_fraction) < u ? lo : hi) = mid;
  }
  return std::pow(10.0, 0.5 * (lo + hi));
}

}  // namespace multizoom::cooling
