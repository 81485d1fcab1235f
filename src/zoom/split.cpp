#include "multizoom/zoom/split.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "multizoom/core/counter_random.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/core/fields.hpp"
#include "multizoom/zoom/region.hpp"

namespace multizoom::zoom {

int refine_side(int refine) {
  for (int k = 1; k * k * k <= refine; ++k)
    if (k * k * k == refine) return k;
  return 0;
}

namespace {

using Mat = std::array<std::array<double, 3>, 3>;

// A uniformly distributed rotation (columns are the rotated axes), from a random unit quaternion
// (Shoemake 1992).
Mat random_rotation(CounterRandom& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double w = a * std::sin(2 * std::numbers::pi * u2),
               x = a * std::cos(2 * std::numbers::pi * u2),
               y = b * std::sin(2 * std::numbers::pi * u3),
               z = b * std::cos(2 * std::numbers::pi * u3);
  return Mat{{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
              {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
              {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
}

// The position x in (-1/2, 1/2) below which a fraction q + 1/2 of the mass of a cell of unit side
// lies when the density there is proportional to 1 + s x (|s| < 2).
double linear_quantile(double q, double s) {
  if (std::abs(s) < 1e-8) return q;
  return (-1.0 + std::sqrt(1.0 + 2.0 * s * (s / 8.0 + q))) / s;
}

}  // namespace

Particles split_particles(const Particles& in, const std::vector<double>& grad,
                          const SplitParams& prm, std::uint64_t stream, bool virialise,
                          std::uint64_t& next_id) {
  const int k = refine_side(prm.refine);
  if (k == 0)
    throw InputError(fmt::format("refine {}: must be a cube (1, 8, 27, ...)", prm.refine));
  if (!grad.empty() && grad.size() != 6 * in.size())
    throw RunError(fmt::format("split: {} gradients for {} particles", grad.size() / 6, in.size()));
  if (k == 1) return in;
  const int nc = k * k * k;
  Particles out;
  out.resize(in.size() * nc);
  std::vector<std::array<double, 3>> off(nc), dv(nc);
  for (std::size_t i = 0; i < in.size(); ++i) {
    CounterRandom rng(prm.seed, in.id[i] * 0x100000001B3ull + stream);
    const double m = in.mass[i];
    const bool gas = in.type[i] == static_cast<std::uint8_t>(Species::Gas) && in.rho[i] > 0;
    const double rho = gas ? in.rho[i] : prm.dm_density;
    if (!(rho > 0))
      throw RunError(
          fmt::format("split: particle {} has no density to size its children by", in.id[i]));
    const double L = std::cbrt(m / rho);
    const double* g = grad.empty() ? nullptr : &grad[6 * i];
    const Mat R = random_rotation(rng);
    // Slopes of the density across the cell along the rotated axes, kept where it stays positive.
    double s[3] = {0, 0, 0};
    if (g && gas)
      for (int a = 0; a < 3; ++a)
        s[a] = std::clamp((g[0] * R[0][a] + g[1] * R[1][a] + g[2] * R[2][a]) * L / rho, -1.8, 1.8);
    int c = 0;
    for (int ia = 0; ia < k; ++ia)
      for (int ib = 0; ib < k; ++ib)
        for (int ic = 0; ic < k; ++ic, ++c) {
          const int idx[3] = {ia, ib, ic};
          double xr[3];
          for (int a = 0; a < 3; ++a) xr[a] = linear_quantile((idx[a] + 0.5) / k - 0.5, s[a]);
          for (int d = 0; d < 3; ++d)
            off[c][d] = L * (R[d][0] * xr[0] + R[d][1] * xr[1] + R[d][2] * xr[2]);
        }
    // Velocity dispersion of a virialised clump: Gaussian deviations without net momentum,
    // scaled so that their kinetic energy is dispersion / 2 times |W| of the children.
    for (auto& v : dv) v = {0, 0, 0};
    if (virialise && prm.dispersion > 0 && prm.G > 0) {
      std::array<double, 3> mean{0, 0, 0};
      for (auto& v : dv)
        for (int d = 0; d < 3; ++d) {
          v[d] = rng.normal();
          mean[d] += v[d] / nc;
        }
      double k2 = 0, w = 0;
      for (int a = 0; a < nc; ++a) {
        for (int d = 0; d < 3; ++d) dv[a][d] -= mean[d];
        k2 += dv[a][0] * dv[a][0] + dv[a][1] * dv[a][1] + dv[a][2] * dv[a][2];
        for (int b = a + 1; b < nc; ++b) {
          const double dx = off[a][0] - off[b][0], dy = off[a][1] - off[b][1],
                       dz = off[a][2] - off[b][2];
          w += 1.0 / std::sqrt(dx * dx + dy * dy + dz * dz);
        }
      }
      const double mc = m / nc;
      const double kin = 0.5 * mc * k2, target = 0.5 * prm.dispersion * prm.G * mc * mc * w;
      const double f = kin > 0 ? std::sqrt(target / kin) : 0.0;
      for (auto& v : dv)
        for (int d = 0; d < 3; ++d) v[d] *= f;
    }
    for (int a = 0; a < nc; ++a) {
      const std::size_t o = i * nc + a;
      copy_row(out, o, in, i);
      out.x[o] += off[a][0];
      out.y[o] += off[a][1];
      out.z[o] += off[a][2];
      out.vx[o] += dv[a][0];
      out.vy[o] += dv[a][1];
      out.vz[o] += dv[a][2];
      out.mass[o] = m / nc;
      out.id[o] = next_id++;
      out.parent_id[o] = in.id[i];
      if (in.type[i] == static_cast<std::uint8_t>(Species::Gas)) {
        double drho = 0, du = 0;
        if (g)
          for (int d = 0; d < 3; ++d) {
            drho += g[d] * off[a][d];
            du += g[3 + d] * off[a][d];
          }
        out.u[o] = std::max(0.25 * in.u[i], in.u[i] + du);
        if (in.rho[i] > 0) {
          out.rho[o] = std::max(0.25 * in.rho[i], in.rho[i] + drho);
          out.hsml[o] = in.hsml[i] / k * std::cbrt(in.rho[i] / out.rho[o]);
        }
      }
    }
  }
  return out;
}

}  // namespace multizoom::zoom
