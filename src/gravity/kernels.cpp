// The interaction kernels, compiled with -ffast-math (see kernels.hpp).
#include "kernels.hpp"

namespace multizoom::gravity::kernel {

namespace {

// Cubic-spline softening (Monaghan & Lattanzio 1985 kernel, GADGET-2 form) with support h: returns
// the force factor f (a = G m f d) and the potential w (phi = G m w) at r^2 = r2 >= 0; Newtonian
// beyond h. Branch-free so that it vectorises.
inline void spline(float r2, float h, float hinv, float& f, float& w) {
  const float r2s = r2 > 1e-30f ? r2 : 1e-30f;
  const float rinv = 1.0f / std::sqrt(r2s);
  const float r = r2s * rinv;
  const float u = r * hinv;
  const float h3 = hinv * hinv * hinv;
  const float u2 = u * u;
  const float f1 = h3 * (10.666667f + u2 * (32.0f * u - 38.4f));
  const float w1 = hinv * (-2.8f + u2 * (5.333333f + u2 * (6.4f * u - 9.6f)));
  const float uinv = 1.0f / (u > 0.5f ? u : 0.5f);
  const float f2 = h3 * (21.333333f - 48.0f * u + 38.4f * u2 - 10.666667f * u2 * u -
                         0.066667f * uinv * uinv * uinv);
  const float w2 = hinv * (-3.2f + 0.066667f * uinv +
                           u2 * (10.666667f + u * (-16.0f + u * (9.6f - 2.133333f * u))));
  const float fn = rinv * rinv * rinv;
  const float wn = -rinv;
  f = u < 0.5f ? f1 : (u < 1.0f ? f2 : fn);
  w = u < 0.5f ? w1 : (u < 1.0f ? w2 : wn);
  (void)h;
}

// Particle-particle with spline softening (same masking as the Plummer version).
Acc particles_spline(const Lists& L, float tx, float ty, float tz, float h, std::uint32_t self) {
  const std::size_t n = L.n_particles();
  const float* __restrict px = L.part(0);
  const float* __restrict py = L.part(1);
  const float* __restrict pz = L.part(2);
  const float* __restrict pm = L.part(3);
  const std::uint32_t* __restrict id = L.pid();
  const float hinv = 1.0f / h;
  float ax = 0, ay = 0, az = 0, pot = 0;
#pragma omp simd reduction(+ : ax, ay, az, pot)
  for (std::size_t j = 0; j < n; ++j) {
    const float dx = px[j] - tx, dy = py[j] - ty, dz = pz[j] - tz;
    const bool me = id[j] == self;
    const float m = me ? 0.0f : pm[j];
    float f, w;
    spline(dx * dx + dy * dy + dz * dz, h, hinv, f, w);
    ax += m * f * dx;
    ay += m * f * dy;
    az += m * f * dz;
    pot += m * w;
  }
  return {ax, ay, az, pot};
}

// Particle-cell with spline softening: the Newtonian quadrupole expansion beyond h, the softened
// monopole alone inside h (cells are rarely accepted that close).
Acc cells_spline(const Lists& L, float tx, float ty, float tz, float h, bool quadrupole) {
  const std::size_t n = L.n_cells();
  const float* __restrict cx = L.cell(0);
  const float* __restrict cy = L.cell(1);
  const float* __restrict cz = L.cell(2);
  const float* __restrict cm = L.cell(3);
  const float* __restrict q0 = L.cell(4);
  const float* __restrict q1 = L.cell(5);
  const float* __restrict q2 = L.cell(6);
  const float* __restrict q3 = L.cell(7);
  const float* __restrict q4 = L.cell(8);
  const float* __restrict q5 = L.cell(9);
  const float hinv = 1.0f / h;
  const float qon = quadrupole ? 1.0f : 0.0f;
  float ax = 0, ay = 0, az = 0, pot = 0;
#pragma omp simd reduction(+ : ax, ay, az, pot)
  for (std::size_t j = 0; j < n; ++j) {
    const float dx = cx[j] - tx, dy = cy[j] - ty, dz = cz[j] - tz;
    const float r2 = dx * dx + dy * dy + dz * dz;
    float f, w;
    spline(r2, h, hinv, f, w);
    const float r2s = r2 > 1e-30f ? r2 : 1e-30f;
    const float psi2 = 1.0f / r2s;
    const float far = r2 >= h * h ? qon : 0.0f;
    const float g2 = far * std::sqrt(psi2) * psi2 * psi2;  // psi^5
    const float g3 = g2 * psi2;                            // psi^7
    const float qdx = q0[j] * dx + q1[j] * dy + q2[j] * dz;
    const float qdy = q1[j] * dx + q3[j] * dy + q4[j] * dz;
    const float qdz = q2[j] * dx + q4[j] * dy + q5[j] * dz;
    const float dqd = dx * qdx + dy * qdy + dz * qdz;
    const float radial = cm[j] * f + 2.5f * g3 * dqd;
    ax += radial * dx - g2 * qdx;
    ay += radial * dy - g2 * qdy;
    az += radial * dz - g2 * qdz;
    pot += cm[j] * w - 0.5f * g2 * dqd;
  }
  return {ax, ay, az, pot};
}

// Particle-particle: `self` is the tree index of the target (its own entry is masked out), or
// UINT32_MAX when the target is not a source.
Acc particles(const Lists& L, float tx, float ty, float tz, float eps2, std::uint32_t self) {
  const std::size_t n = L.n_particles();
  const float* __restrict px = L.part(0);
  const float* __restrict py = L.part(1);
  const float* __restrict pz = L.part(2);
  const float* __restrict pm = L.part(3);
  const std::uint32_t* __restrict id = L.pid();
  float ax = 0, ay = 0, az = 0, pot = 0;
#pragma omp simd reduction(+ : ax, ay, az, pot)
  for (std::size_t j = 0; j < n; ++j) {
    const float dx = px[j] - tx, dy = py[j] - ty, dz = pz[j] - tz;
    const bool me = id[j] == self;
    const float u = me ? 1.0f : dx * dx + dy * dy + dz * dz + eps2;
    const float m = me ? 0.0f : pm[j];
    const float psi = 1.0f / std::sqrt(u);
    const float mpsi = m * psi;
    const float g = mpsi * psi * psi;
    ax += g * dx;
    ay += g * dy;
    az += g * dz;
    pot -= mpsi;
  }
  return {ax, ay, az, pot};
}

// Particle-cell, monopole only.
Acc cells_monopole(const Lists& L, float tx, float ty, float tz, float eps2) {
  const std::size_t n = L.n_cells();
  const float* __restrict cx = L.cell(0);
  const float* __restrict cy = L.cell(1);
  const float* __restrict cz = L.cell(2);
  const float* __restrict cm = L.cell(3);
  float ax = 0, ay = 0, az = 0, pot = 0;
#pragma omp simd reduction(+ : ax, ay, az, pot)
  for (std::size_t j = 0; j < n; ++j) {
    const float dx = cx[j] - tx, dy = cy[j] - ty, dz = cz[j] - tz;
    const float u = dx * dx + dy * dy + dz * dz + eps2;
    const float psi = 1.0f / std::sqrt(u);
    const float mpsi = cm[j] * psi;
    const float g = mpsi * psi * psi;
    ax += g * dx;
    ay += g * dy;
    az += g * dz;
    pot -= mpsi;
  }
  return {ax, ay, az, pot};
}

// Particle-cell with quadrupoles.
Acc cells_quadrupole(const Lists& L, float tx, float ty, float tz, float eps2) {
  const std::size_t n = L.n_cells();
  const float* __restrict cx = L.cell(0);
  const float* __restrict cy = L.cell(1);
  const float* __restrict cz = L.cell(2);
  const float* __restrict cm = L.cell(3);
  const float* __restrict q0 = L.cell(4);
  const float* __restrict q1 = L.cell(5);
  const float* __restrict q2 = L.cell(6);
  const float* __restrict q3 = L.cell(7);
  const float* __restrict q4 = L.cell(8);
  const float* __restrict q5 = L.cell(9);
  float ax = 0, ay = 0, az = 0, pot = 0;
#pragma omp simd reduction(+ : ax, ay, az, pot)
  for (std::size_t j = 0; j < n; ++j) {
    const float dx = cx[j] - tx, dy = cy[j] - ty, dz = cz[j] - tz;
    const float u = dx * dx + dy * dy + dz * dz + eps2;
    const float psi = 1.0f / std::sqrt(u);
    const float psi2 = psi * psi;
    const float g1 = cm[j] * psi * psi2;  // M psi^3
    const float g2 = psi * psi2 * psi2;   // psi^5 (times 3 below)
    const float g3 = g2 * psi2;           // psi^7 (times 15 below)
    const float qdx = q0[j] * dx + q1[j] * dy + q2[j] * dz;
    const float qdy = q1[j] * dx + q3[j] * dy + q4[j] * dz;
    const float qdz = q2[j] * dx + q4[j] * dy + q5[j] * dz;
    const float dqd = dx * qdx + dy * qdy + dz * qdz;
    const float radial = g1 + 2.5f * g3 * dqd;  // (1/6) * 15 psi^7 (d.Q.d)
    ax += radial * dx - g2 * qdx;               // (1/3) * 3 psi^5 Q d
    ay += radial * dy - g2 * qdy;
    az += radial * dz - g2 * qdz;
    pot -= cm[j] * psi + 0.5f * g2 * dqd;  // (1/6) * 3 psi^5 (d.Q.d)
  }
  return {ax, ay, az, pot};
}

}  // namespace

void group_kernel(const Lists& L, const float* tx, const float* ty, const float* tz,
                  const std::uint32_t* self, std::size_t n, const Softening& soft, bool quadrupole,
                  float* out_ax, float* out_ay, float* out_az, float* out_pot) {
  const float eps2 = soft.eps2;
  if (soft.spline) {
    const float h = soft.h;
    for (std::size_t k = 0; k < n; ++k) {
      const Acc a = particles_spline(L, tx[k], ty[k], tz[k], h, self[k]);
      const Acc b = cells_spline(L, tx[k], ty[k], tz[k], h, quadrupole);
      out_ax[k] = a.ax + b.ax;
      out_ay[k] = a.ay + b.ay;
      out_az[k] = a.az + b.az;
      out_pot[k] = a.pot + b.pot;
    }
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Acc a = particles(L, tx[k], ty[k], tz[k], eps2, self[k]);
    const Acc b = quadrupole ? cells_quadrupole(L, tx[k], ty[k], tz[k], eps2)
                             : cells_monopole(L, tx[k], ty[k], tz[k], eps2);
    out_ax[k] = a.ax + b.ax;
    out_ay[k] = a.ay + b.ay;
    out_az[k] = a.az + b.az;
    out_pot[k] = a.pot + b.pot;
  }
}

}  // namespace multizoom::gravity::kernel
