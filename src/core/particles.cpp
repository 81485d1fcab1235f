#include "multizoom/core/parallel.hpp"
#include "multizoom/core/particles.hpp"

#include <cmath>

namespace multizoom {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &pot, &mass}) v->resize(n, 0.0);
  id.resize(n, 0);
  type.resize(n, 0);
}

void Particles::push_back(std::uint8_t t, std::uint64_t ident, double m, std::array<double, 3> pos,
                          std::array<double, 3> vel) {
  x.push_back(pos[0]);
  y.push_back(pos[1]);
  z.push_back(pos[2]);
  vx.push_back(vel[0]);
  vy.push_back(vel[1]);
  vz.push_back(vel[2]);
  for (auto* v : {&ax, &ay, &az, &pot}) v->push_back(0.0);
  mass.push_back(m);
  id.push_back(ident);
  type.push_back(t);
}

namespace {
template <class T>
void apply(std::vector<T>& v, std::span<const std::size_t> perm, std::vector<T>& scratch) {
  scratch.resize(v.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) scratch[i] = v[perm[i]];
  v.swap(scratch);
}
}  // namespace

void Particles::permute(std::span<const std::size_t> perm) {
  std::vector<double> sd;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &pot, &mass}) apply(*v, perm, sd);
  std::vector<std::uint64_t> si;
  apply(id, perm, si);
  std::vector<std::uint8_t> st;
  apply(type, perm, st);
}

std::array<std::uint64_t, kNumTypes> Particles::count_by_type() const {
  std::array<std::uint64_t, kNumTypes> c{};
  for (auto t : type) ++c[t];
  return c;
}

Diagnostics diagnostics(const Particles& p) {
  Diagnostics d;
  double ek = 0, ep = 0, px = 0, py = 0, pz = 0, pabs = 0;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) reduction(+ : ek, ep, px, py, pz, pabs) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double m = p.mass[i];
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    ek += 0.5 * m * v2;
    ep += 0.5 * m * p.pot[i];
    px += m * p.vx[i];
    py += m * p.vy[i];
    pz += m * p.vz[i];
    pabs += m * std::sqrt(v2);
  }
  d.e_kin = ek;
  d.e_pot = ep;
  d.momentum = {px, py, pz};
  d.abs_momentum = pabs;
  return d;
}

}  // namespace multizoom
