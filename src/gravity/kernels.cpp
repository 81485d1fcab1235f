// The interaction kernels, compiled with -ffast-math (see kernels.hpp).
#include "kernels.hpp"

namespace multizoom::gravity::kernel {

namespace {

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
    const float g1 = cm[j] * psi * psi2;          // M psi^3
    const float g2 = psi * psi2 * psi2;           // psi^5 (times 3 below)
    const float g3 = g2 * psi2;                   // psi^7 (times 15 below)
    const float qdx = q0[j] * dx + q1[j] * dy + q2[j] * dz;
    const float qdy = q1[j] * dx + q3[j] * dy + q4[j] * dz;
    const float qdz = q2[j] * dx + q4[j] * dy + q5[j] * dz;
    const float dqd = dx * qdx + dy * qdy + dz * qdz;
    const float radial = g1 + 2.5f * g3 * dqd;    // (1/6) * 15 psi^7 (d.Q.d)
    ax += radial * dx - g2 * qdx;                 // (1/3) * 3 psi^5 Q d
    ay += radial * dy - g2 * qdy;
    az += radial * dz - g2 * qdz;
    pot -= cm[j] * psi + 0.5f * g2 * dqd;         // (1/6) * 3 psi^5 (d.Q.d)
  }
  return {ax, ay, az, pot};
}

}  // namespace

void group_kernel(const Lists& L, const float* tx, const float* ty, const float* tz,
                  const std::uint32_t* self, std::size_t n, float eps2, bool quadrupole, float* out_ax,
                  float* out_ay, float* out_az, float* out_pot) {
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
