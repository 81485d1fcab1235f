#include "multizoom/cosmology/params.hpp"

#include <fmt/format.h>

#include <cmath>

#include "multizoom/core/error.hpp"

namespace multizoom::cosmology {

using config::key;

double hubble0_internal(double h, const Units& units) {
  const double h0_per_s = h * 100.0e5 / kMpcCm;  // 100 h km/s/Mpc in 1/s
  return h0_per_s * units.time_in_s();
}

config::Section schema() {
  using config::Kind;
  return {
      "cosmology",
      {key("enabled", Kind::Bool, "false",
           "comoving integration (time.begin/end then come from z_begin/z_end; gravity, and SPH "
           "for gas with hydro.enabled; docs/cosmology.md#the-cosmology-section)"),
       key("omega_m", Kind::Double, "0.3", "matter density parameter today", 0.0, INFINITY, true),
       key("omega_lambda", Kind::Double, "0.7",
           "cosmological constant today (omega_k = 1 - omega_m - omega_lambda - omega_r)"),
       key("omega_r", Kind::Double, "0.0", "radiation density parameter today", 0.0),
       key("omega_b", Kind::Double, "0.05",
           "baryon density parameter today (<= omega_m; the IC maker's gas/dark-matter mass "
           "split)",
           0.0),
       key("h", Kind::Double, "0.7", "H0 / (100 km/s/Mpc)", 0.0, INFINITY, true),
       key("z_begin", Kind::Double, "45", "start redshift (the paper's z = 45)", -1.0, INFINITY,
           true),
       key("z_end", Kind::Double, "0", "end redshift (< z_begin)", -1.0, INFINITY, true),
       key("hubble0", Kind::Double, std::nullopt,
           "H0 in internal units; idealised units only, required there (with a unit system "
           "H0 = 100 h km/s/Mpc)",
           0.0, INFINITY, true)}};
}

namespace {

// The first scale factor in (0, a_max] where P(a) = a^4 E^2 <= 0, or 0 if none: P(0+) > 0 (omega_m
// > 0), and 10^4 logarithmically spaced samples from 1e-8 a_max resolve any sign change of the
// quartic in practice.
double first_stop(const Background& bg, double a_max) {
  constexpr int kSamples = 10000;
  for (int i = 0; i <= kSamples; ++i) {
    const double a = a_max * std::pow(1e-8, 1.0 - static_cast<double>(i) / kSamples);
    if (!(bg.p_of_a(a) > 0.0)) return a;
  }
  return 0.0;
}

void check_combinations(const Params& p, bool physical, bool has_hubble0,
                        const std::string& origin) {
  if (physical && has_hubble0)
    throw InputError(
        fmt::format("{}: cosmology.hubble0: given with a unit system, where H0 = 100 "
                    "h km/s/Mpc comes from cosmology.h; remove one of them",
                    origin));
  if (!physical && !has_hubble0)
    throw InputError(
        fmt::format("{}: cosmology.hubble0: required key is missing (H0 in internal "
                    "units) in idealised units; or give a unit system in `units`",
                    origin));
  if (p.omega_b > p.densities.omega_m)
    throw InputError(fmt::format("{}: cosmology.omega_b: {} is larger than omega_m = {}", origin,
                                 p.omega_b, p.densities.omega_m));
  if (!(p.z_end < p.z_begin))
    throw InputError(fmt::format("{}: cosmology.z_end: {} is not below z_begin = {}", origin,
                                 p.z_end, p.z_begin));
  const Background bg(p.densities);
  const double stop = first_stop(bg, p.a_end());
  if (stop > 0.0 && stop < 1.0)
    throw InputError(
        fmt::format("{}: cosmology.omega_lambda: with omega_m = {} and omega_lambda = "
                    "{} the expansion has no big bang (H^2 < 0 at a = {:.4g})",
                    origin, p.densities.omega_m, p.densities.omega_lambda, stop));
  if (stop > 0.0)
    throw InputError(
        fmt::format("{}: cosmology.z_end: the universe recollapses at a = {:.4g} "
                    "(z = {:.4g}) before z_end = {}",
                    origin, stop, 1.0 / stop - 1.0, p.z_end));
}

}  // namespace

Params parse(const YAML::Node& sec, const Units& units, const std::string& origin) {
  Params p;
  p.enabled = sec["enabled"].as<bool>();
  p.densities.omega_m = sec["omega_m"].as<double>();
  p.densities.omega_lambda = sec["omega_lambda"].as<double>();
  p.densities.omega_r = sec["omega_r"].as<double>();
  p.omega_b = sec["omega_b"].as<double>();
  p.h = sec["h"].as<double>();
  p.z_begin = sec["z_begin"].as<double>();
  p.z_end = sec["z_end"].as<double>();
  const bool has_hubble0 = static_cast<bool>(sec["hubble0"]);
  if (has_hubble0)
    p.densities.hubble0 = sec["hubble0"].as<double>();
  else if (units.physical)
    p.densities.hubble0 = hubble0_internal(p.h, units);
  else
    p.densities.hubble0 = 0.0;  // unknown; only an error when enabled
  if (p.enabled) check_combinations(p, units.physical, has_hubble0, origin);
  return p;
}

}  // namespace multizoom::cosmology
