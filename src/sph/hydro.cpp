#include "multizoom/sph/hydro.hpp"

#include <fmt/format.h>

#include <cmath>

#include "gas_tree.hpp"
#include "multizoom/core/error.hpp"

namespace multizoom::sph {

using config::key;

config::Section schema() {
  using config::Kind;
  return {
      "hydro",
      {key("enabled", Kind::Bool, "true",
           "SPH for gas particles (PartType0); nothing happens without gas"),
       key("gamma", Kind::Double, "1.6666666666666667", "adiabatic index", 1.0, 10.0, true),
       key("neighbours", Kind::Double, "25", "kernel-weighted neighbour number (paper: 25)", 1.0,
           1000.0),
       key("alpha", Kind::Double, "1.0", "Monaghan viscosity alpha (paper: 1)", 0.0, 10.0),
       key("beta", Kind::Double, "2.0", "Monaghan viscosity beta (paper: 2)", 0.0, 20.0),
       key("kernel", Kind::String, "cubic_spline",
           "cubic_spline (M4, the paper's), wendland_c2 or wendland_c4 (support radius convention: "
           "docs/sph.md#kernels-and-the-smoothing-length-convention)"),
       key("tolerance", Kind::Double, "1e-4",
           "relative tolerance on the neighbour number of each smoothing length", 0.0, 0.5, true),
       key("max_iterations", Kind::Int, "60",
           "bound on the smoothing-length iterations (a warning counts the particles that stop "
           "there)",
           1, 1000),
       key("balsara", Kind::Bool, "false",
           "Balsara (1995) switch: less viscosity in shear flows (off: the paper's scheme)"),
       key("energy_equation", Kind::String, "asymmetric",
           "asymmetric (P_i/rho_i^2, Monaghan 1992; the default: conserves energy in blasts "
           "into cold gas) or symmetric (1/2 (P_i/rho_i^2 + P_j/rho_j^2), the paper's: drives "
           "cold neighbours of hot particles below u = 0, and the clamp at 0 creates energy, "
           "counted in the timeline column E_clamp); docs/sph.md")}};
}

HydroParams parse(const YAML::Node& s, const std::string& origin) {
  HydroParams h;
  h.enabled = s["enabled"].as<bool>();
  KernelType k{};
  const std::string name = s["kernel"].as<std::string>();
  if (!parse_kernel(name, k))
    throw InputError(
        fmt::format("{}: hydro.kernel: '{}' is not one of cubic_spline, wendland_c2, "
                    "wendland_c4",
                    origin, name));
  h.density.kernel = k;
  h.density.neighbours = s["neighbours"].as<double>();
  h.density.tolerance = s["tolerance"].as<double>();
  h.density.max_iterations = s["max_iterations"].as<int>();
  h.forces.kernel = k;
  h.forces.gamma = s["gamma"].as<double>();
  h.forces.alpha = s["alpha"].as<double>();
  h.forces.beta = s["beta"].as<double>();
  h.forces.balsara = s["balsara"].as<bool>();
  const std::string eq = s["energy_equation"].as<std::string>();
  if (eq == "symmetric" || eq == "asymmetric")
    h.forces.energy = eq == "symmetric" ? EnergyEquation::Symmetric : EnergyEquation::Asymmetric;
  else
    throw InputError(
        fmt::format("{}: hydro.energy_equation: '{}' is not one of symmetric, "
                    "asymmetric",
                    origin, eq));
  return h;
}

std::vector<std::pair<std::string, double>> header_numbers(const HydroParams& h) {
  return {{"Gamma", h.forces.gamma},
          {"DesNumNgb", h.density.neighbours},
          {"ArtViscAlpha", h.forces.alpha},
          {"ArtViscBeta", h.forces.beta}};
}

std::vector<std::pair<std::string, std::string>> header_strings(const HydroParams& h) {
  return {{"SPHKernel", kernel_name(h.density.kernel)},
          {"SmoothingLengthConvention",
           "support radius H (W = 0 beyond H); Monaghan's h = H / 2 for cubic_spline"}};
}

HydroWorkspace::HydroWorkspace() = default;
HydroWorkspace::~HydroWorkspace() = default;
HydroWorkspace::HydroWorkspace(HydroWorkspace&&) noexcept = default;
HydroWorkspace& HydroWorkspace::operator=(HydroWorkspace&&) noexcept = default;

namespace {

// Densities, then forces, on a tree already built (one tree for both loops: the positions do not
// change).
HydroStats step_on_tree(const GasTree& gt, Particles& p, const Particles& ghosts,
                        const Periodicity& per, const HydroParams& prm, HydroWorkspace& ws,
                        std::span<double> h_over_vsig) {
  HydroStats st;
  VelocityGradients* grad = prm.forces.balsara ? &ws.grad : nullptr;
  st.density = density_on_tree(gt, p, ghosts, per, prm.density, grad);
  st.forces = forces_on_tree(gt, p, ghosts, per, prm.forces, grad, p.hax, p.hay, p.haz, p.dudt,
                             ws.force_state, h_over_vsig.empty() ? nullptr : h_over_vsig.data());
  return st;
}

}  // namespace

HydroStats hydro_step(Particles& p, const Particles& ghosts, const Periodicity& per,
                      const HydroParams& prm, HydroWorkspace& ws) {
  return step_on_tree(rebuilt_gas_tree(ws, p, ghosts, per), p, ghosts, per, prm, ws, {});
}

HydroStats hydro_step(Particles& p, std::span<const std::size_t> members, const Particles& ghosts,
                      const Periodicity& per, const HydroParams& prm, HydroWorkspace& ws,
                      const Kinematics& kin, std::span<double> h_over_vsig) {
  return step_on_tree(rebuilt_gas_tree(ws, p, members, ghosts, per, kin), p, ghosts, per, prm, ws,
                      h_over_vsig);
}

DensityStats density_of(Particles& p, std::span<const std::size_t> members, const Periodicity& per,
                        const DensityParams& prm, HydroWorkspace& ws) {
  const Particles none;
  return density_on_tree(rebuilt_gas_tree(ws, p, members, none, per, Kinematics{}), p, none, per,
                         prm, nullptr);
}

HydroStats hydro_step(Particles& p, const Periodicity& per, const HydroParams& prm) {
  HydroWorkspace ws;
  return hydro_step(p, Particles{}, per, prm, ws);
}

}  // namespace multizoom::sph
