#include "multizoom/core/particles.hpp"

#include <algorithm>
#include <cmath>

#include "multizoom/core/fields.hpp"
#include "multizoom/core/parallel.hpp"

namespace multizoom {

void Particles::resize(std::size_t n) {
  for_each_field(*this, [n](auto& v, const Field&) { v.resize(n, 0); });
}

void Particles::push_back(std::uint8_t t, std::uint64_t ident, double m, std::array<double, 3> pos,
                          std::array<double, 3> vel) {
  // Every array grows by one (zero), then the given fields are set.
  for_each_field(*this, [](auto& v, const Field&) { v.push_back(0); });
  const std::size_t i = size() - 1;
  x[i] = pos[0];
  y[i] = pos[1];
  z[i] = pos[2];
  vx[i] = vel[0];
  vy[i] = vel[1];
  vz[i] = vel[2];
  mass[i] = m;
  id[i] = ident;
  type[i] = t;
}

namespace {
template <class T>
void apply(std::vector<T>& v, std::span<const std::size_t> perm) {
  std::vector<T> scratch(v.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v.size());
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t i = 0; i < n; ++i) scratch[i] = v[perm[i]];
  v.swap(scratch);
}
}  // namespace

void Particles::permute(std::span<const std::size_t> perm) {
  for_each_field(*this, [perm](auto& v, const Field&) { apply(v, perm); });
}

std::array<std::uint64_t, kNumTypes> Particles::count_by_type() const {
  std::array<std::uint64_t, kNumTypes> c{};
  for (auto t : type) ++c[t];
  return c;
}

std::size_t particle_bytes() {
  std::size_t b = 0;
  Particles none;
  for_each_field(none, [&b](auto& v, const Field&) { b += sizeof(v[0]); });
  return b;
}

void copy_row(Particles& dst, std::size_t o, const Particles& src, std::size_t i) {
  for_each_field_pair(dst, src, [o, i](auto& d, const auto& s, const Field&) { d[o] = s[i]; });
}

Particles select(const Particles& src, std::span<const std::size_t> idx) {
  Particles out;
  out.resize(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) copy_row(out, k, src, idx[k]);
  return out;
}

void append(Particles& dst, const Particles& src) {
  for_each_field_pair(dst, src, [](auto& d, const auto& s, const Field&) {
    d.insert(d.end(), s.begin(), s.end());
  });
}
Diagnostics diagnostics(const Particles& p) {
  // Fixed blocks summed serially, then the block sums in order: the result does not depend on the
  // thread count or scheduling (an OpenMP reduction combines in arrival order).
  constexpr std::size_t kBlock = 4096;
  const std::size_t n = p.size();
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  std::vector<std::array<double, 7>> part(nb);
  const std::ptrdiff_t snb = static_cast<std::ptrdiff_t>(nb);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::ptrdiff_t b = 0; b < snb; ++b) {
    std::array<double, 7> s{};
    const std::size_t end = std::min(n, static_cast<std::size_t>(b + 1) * kBlock);
    for (std::size_t i = static_cast<std::size_t>(b) * kBlock; i < end; ++i) {
      const double m = p.mass[i];
      const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
      s[0] += 0.5 * m * v2;
      s[1] += 0.5 * m * p.pot[i];
      s[2] += m * p.vx[i];
      s[3] += m * p.vy[i];
      s[4] += m * p.vz[i];
      s[5] += m * std::sqrt(v2);
      s[6] += m * p.u[i];
    }
    part[b] = s;
  }
  std::array<double, 7> t{};
  for (const auto& s : part)
    for (int k = 0; k < 7; ++k) t[k] += s[k];
  Diagnostics d;
  d.e_kin = t[0];
  d.e_pot = t[1];
  d.momentum = {t[2], t[3], t[4]};
  d.abs_momentum = t[5];
  d.e_therm = t[6];
  return d;
}

}  // namespace multizoom
