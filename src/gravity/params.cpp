#include <fmt/format.h>

#include <algorithm>

#include "multizoom/core/error.hpp"
#include "multizoom/gravity/gravity.hpp"

namespace multizoom::gravity {

using config::key;

config::Section schema() {
  using config::Kind;
  config::Section s{"gravity", {}};
  s.keys.push_back(key("enabled", Kind::Bool, "true",
                       "self-gravity on or off (off: accelerations and potentials are zero)"));
  s.keys.push_back(
      key("softening", Kind::Double, std::nullopt,
          "softening length eps (internal units): Plummer eps, or the Plummer-equivalent length of "
          "the spline; 0: no softening; required when enabled (docs/gravity.md)",
          0.0));
  s.keys.push_back(
      key("softening_kernel", Kind::String, "plummer",
          "plummer (Plummer softening), or spline (cubic spline of support 2.8 softening, "
          "GADGET's Plummer-equivalent convention)"));
  s.keys.push_back(key("method", Kind::String, "tree", "tree (Barnes-Hut) or direct (summation)"));
  s.keys.push_back(
      key("opening", Kind::String, "geometric",
          "tree opening criterion: geometric (Barnes-Hut theta) or relative (GADGET)"));
  s.keys.push_back(
      key("opening_angle", Kind::Double, "0.8",
          "Barnes-Hut opening angle theta (geometric criterion, and the first pass of the "
          "relative one)",
          0.0, 2.0, true));
  s.keys.push_back(
      key("tolerance", Kind::Double, "0.005",
          "relative criterion (its alpha): a node is accepted when G M s^2 / d^4 <= tolerance "
          "|a_old|",
          0.0, 1.0, true));
  s.keys.push_back(key("quadrupole", Kind::Bool, "true",
                       "quadrupole moments in the tree expansion (else monopole only)"));
  s.keys.push_back(key("leaf_size", Kind::Int, "24", "most particles in a tree leaf", 1, 256));
  s.keys.push_back(
      key("group_size", Kind::Int, "128", "most targets sharing one tree walk", 1, 4096));
  s.keys.push_back(
      key("ewald_table", Kind::Int, "32",
          "Ewald correction table intervals per axis on [0, L/2] (tree; the direct reference "
          "uses at least 64)",
          8, 256));
  s.keys.push_back(
      key("ewald_cut", Kind::Double, "0.125",
          "periodic tree: nearest images and the Ewald correction are taken per node of side "
          "<= ewald_cut L",
          0.0, 0.5, true));
  return s;
}

Params parse(const YAML::Node& sec, double G, const std::string& origin) {
  Params p;
  p.enabled = sec["enabled"].as<bool>();
  p.G = G;
  p.method = sec["method"].as<std::string>();
  if (p.method != "tree" && p.method != "direct")
    throw InputError(
        fmt::format("{}: gravity.method: '{}' is not one of tree, direct", origin, p.method));
  const std::string sk = sec["softening_kernel"].as<std::string>();
  if (sk != "plummer" && sk != "spline")
    throw InputError(fmt::format("{}: gravity.softening_kernel: '{}' is not one of plummer, spline",
                                 origin, sk));
  p.spline = sk == "spline";
  const std::string op = sec["opening"].as<std::string>();
  if (op == "geometric")
    p.opening = Opening::Geometric;
  else if (op == "relative")
    p.opening = Opening::Relative;
  else
    throw InputError(
        fmt::format("{}: gravity.opening: '{}' is not one of geometric, relative", origin, op));
  p.opening_angle = sec["opening_angle"].as<double>();
  p.tolerance = sec["tolerance"].as<double>();
  p.quadrupole = sec["quadrupole"].as<bool>();
  p.leaf_size = sec["leaf_size"].as<int>();
  p.group_size = sec["group_size"].as<int>();
  p.ewald_table = sec["ewald_table"].as<int>();
  p.ewald_cut = sec["ewald_cut"].as<double>();
  if (sec["softening"]) {
    p.softening = sec["softening"].as<double>();
  } else if (p.enabled) {
    throw InputError(
        fmt::format("{}: gravity.softening: required key is missing (Plummer softening "
                    "length; 0 for none) while gravity.enabled is true",
                    origin));
  }
  return p;
}

void compute_self_gravity(const Solver& solver, Particles& p, bool previous_valid) {
  Sources s{p.x.data(), p.y.data(), p.z.data(), p.mass.data(), p.size()};
  Targets t{p.x.data(),  p.y.data(),   p.z.data(), p.ax.data(), p.ay.data(),
            p.az.data(), p.pot.data(), p.size(),   true,        previous_valid};
  solver.compute(s, t);
}

std::vector<std::pair<std::string, std::string>> header_strings(const Params& p,
                                                                const Solver& solver) {
  return {{"SofteningKernel", p.spline ? "spline" : "plummer"}, {"GravitySolver", solver.name()}};
}

void clear_gravity(Particles& p) {
  for (auto* v : {&p.ax, &p.ay, &p.az, &p.pot}) std::fill(v->begin(), v->end(), 0.0);
}

}  // namespace multizoom::gravity
