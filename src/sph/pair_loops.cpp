#include "pair_loops.hpp"

#include <algorithm>
#include <cmath>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace multizoom::sph {

namespace {

// Branch-free w(q) and dw/dq for q in [0, 1) (callers mask q >= 1).
template <KernelType K>
inline double w_of(double q) {
  const double a = 1.0 - q;
  if constexpr (K == KernelType::CubicSpline) {
    const double inner = 1.0 - 6.0 * q * q + 6.0 * q * q * q, outer = 2.0 * a * a * a;
    return q <= 0.5 ? inner : outer;
  } else if constexpr (K == KernelType::WendlandC2) {
    return a * a * a * a * (1.0 + 4.0 * q);
  } else {
    const double a3 = a * a * a;
    return a3 * a3 * (1.0 + 6.0 * q + 35.0 / 3.0 * q * q);
  }
}

template <KernelType K>
inline double dw_of(double q) {
  const double a = 1.0 - q;
  if constexpr (K == KernelType::CubicSpline) {
    const double inner = -12.0 * q + 18.0 * q * q, outer = -6.0 * a * a;
    return q <= 0.5 ? inner : outer;
  } else if constexpr (K == KernelType::WendlandC2) {
    return -20.0 * q * a * a * a;
  } else {
    const double a5 = a * a * a * a * a;
    return -56.0 / 3.0 * q * a5 * (1.0 + 5.0 * q);
  }
}

template <KernelType K>
KernelSums density_sums_k(const double* r2, const double* m, std::size_t n, double H) {
  const double invH = 1.0 / H, H2 = H * H;
  double sw = 0, sdw = 0, smw = 0, cnt = 0;
#pragma omp simd reduction(+ : sw, sdw, smw, cnt)
  for (std::size_t j = 0; j < n; ++j) {
    const bool in = r2[j] < H2;
    const double q = std::min(std::sqrt(r2[j]) * invH, 1.0);
    const double w = w_of<K>(q), dw = dw_of<K>(q);
    sw += in ? w : 0.0;
    sdw += in ? -dw * q : 0.0;
    smw += in ? m[j] * w : 0.0;
    cnt += in ? 1.0 : 0.0;
  }
  return {sw, sdw, smw, static_cast<std::size_t>(cnt)};
}

// Co: comoving variables (forces.hpp); without it the code is the non-comoving loop unchanged.
template <KernelType K, bool Co>
ForceSums force_sums_k(const ForceParams& prm, const ForceTarget& ta, const ForceCandidates& b,
                       const std::uint32_t* sel) {
  const double sigma = kernel_sigma(K);
  double ax = 0, ay = 0, az = 0, du = 0, vsig = ta.c;
  const bool asym = prm.energy == EnergyEquation::Asymmetric;
  const double hubble_a2 = prm.comoving.hubble_a2, fac_mu = prm.comoving.fac_mu;
  // Loop invariants as locals: GCC 12 does not vectorise the loop when it reads them through the
  // references (it cannot hoist the loads past the simd reduction arrays).
  const double alpha = prm.alpha, beta = prm.beta;
  const ForceTarget a = ta;
#pragma omp simd reduction(+ : ax, ay, az, du) reduction(max : vsig)
  for (std::size_t k = 0; k < b.n; ++k) {
    const std::size_t j = sel[k];
    const double dx = a.x - b.x[j], dy = a.y - b.y[j], dz = a.z - b.z[j];
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double Hab = 0.5 * (a.H + b.H[j]);
    const bool in = r2 < Hab * Hab && r2 > 0.0;
    const double r = std::sqrt(std::max(r2, 1e-300));
    const double invr = 1.0 / r, invH = 1.0 / Hab;
    const double q = std::min(r * invH, 1.0);
    const double invH2 = invH * invH;
    const double dWdr = sigma * invH2 * invH2 * dw_of<K>(q);
    const double dvx = a.vx - b.vx[j], dvy = a.vy - b.vy[j], dvz = a.vz - b.vz[j];
    const double vr = dvx * dx + dvy * dy + dvz * dz;
    const double h = 0.5 * Hab;
    double vrc = vr;  // the approach speed the viscosity sees
    if constexpr (Co) vrc = vr + hubble_a2 * r2;
    double mu = vrc < 0.0 ? h * vrc / (r2 + 0.01 * h * h) : 0.0;
    if constexpr (Co) mu *= fac_mu;
    const double cab = 0.5 * (a.c + b.c[j]);
    const double rhoab = 0.5 * (a.rho + b.rho[j]);
    const double visc = (-alpha * cab * mu + beta * mu * mu) / rhoab * 0.5 * (a.fb + b.fb[j]);
    const double f = in ? b.m[j] * (a.pr + b.pr[j] + visc) * dWdr * invr : 0.0;
    ax -= f * dx;
    ay -= f * dy;
    az -= f * dz;
    if constexpr (Co) {
      const double mg = in ? b.m[j] * dWdr * invr : 0.0;
      du += asym ? mg * (a.pr * vr + 0.5 * visc * vrc)
                 : 0.5 * mg * ((a.pr + b.pr[j]) * vr + visc * vrc);
      const double vs = a.c + b.c[j] - 3.0 * std::min(0.0, fac_mu * vrc * invr);
      vsig = std::max(vsig, in ? vs : 0.0);
    } else {
      const double fa = in ? b.m[j] * (a.pr + 0.5 * visc) * dWdr * invr : 0.0;
      du += asym ? fa * vr : 0.5 * f * vr;
      const double vs = a.c + b.c[j] - 3.0 * std::min(0.0, vr * invr);
      vsig = std::max(vsig, in ? vs : 0.0);
    }
  }
  return {ax, ay, az, du, vsig};
}

}  // namespace

KernelSums density_sums(KernelType k, const double* r2, const double* m, std::size_t n, double H) {
  switch (k) {
    case KernelType::CubicSpline:
      return density_sums_k<KernelType::CubicSpline>(r2, m, n, H);
    case KernelType::WendlandC2:
      return density_sums_k<KernelType::WendlandC2>(r2, m, n, H);
    case KernelType::WendlandC4:
      return density_sums_k<KernelType::WendlandC4>(r2, m, n, H);
  }
  return {};
}

ForceSums force_sums(const ForceParams& prm, const ForceTarget& a, const ForceCandidates& b,
                     const std::uint32_t* sel) {
  if (prm.comoving.enabled) switch (prm.kernel) {
      case KernelType::CubicSpline:
        return force_sums_k<KernelType::CubicSpline, true>(prm, a, b, sel);
      case KernelType::WendlandC2:
        return force_sums_k<KernelType::WendlandC2, true>(prm, a, b, sel);
      case KernelType::WendlandC4:
        return force_sums_k<KernelType::WendlandC4, true>(prm, a, b, sel);
    }
  switch (prm.kernel) {
    case KernelType::CubicSpline:
      return force_sums_k<KernelType::CubicSpline, false>(prm, a, b, sel);
    case KernelType::WendlandC2:
      return force_sums_k<KernelType::WendlandC2, false>(prm, a, b, sel);
    case KernelType::WendlandC4:
      return force_sums_k<KernelType::WendlandC4, false>(prm, a, b, sel);
  }
  return {};
}

std::size_t select_within(const float* x, const float* y, const float* z, const float* H,
                          std::size_t n, float xa, float ya, float za, float Ha, float R,
                          std::uint32_t* out) {
  constexpr float grow = 1.0f + kSelectSlack;
  std::size_t k = 0, j = 0;
#if defined(__AVX512F__)
  const __m512 vxa = _mm512_set1_ps(xa), vya = _mm512_set1_ps(ya), vza = _mm512_set1_ps(za);
  const __m512 vR2 = _mm512_set1_ps(R * R * grow), vHa = _mm512_set1_ps(Ha);
  const __m512 vq = _mm512_set1_ps(0.25f * grow);
  __m512i idx = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i step = _mm512_set1_epi32(16);
  for (; j < n; j += 16) {
    const std::size_t left = n - j;
    const __mmask16 live =
        left >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1u << left) - 1u);
    const __m512 dx = _mm512_sub_ps(_mm512_maskz_loadu_ps(live, x + j), vxa);
    const __m512 dy = _mm512_sub_ps(_mm512_maskz_loadu_ps(live, y + j), vya);
    const __m512 dz = _mm512_sub_ps(_mm512_maskz_loadu_ps(live, z + j), vza);
    const __m512 d2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
    __m512 lim = vR2;
    if (H) {
      const __m512 s = _mm512_add_ps(vHa, _mm512_maskz_loadu_ps(live, H + j));
      lim = _mm512_mul_ps(_mm512_mul_ps(s, s), vq);
    }
    const __mmask16 m = _mm512_mask_cmp_ps_mask(live, d2, lim, _CMP_LT_OQ);
    _mm512_storeu_si512(out + k, _mm512_maskz_compress_epi32(m, idx));
    k += static_cast<std::size_t>(__builtin_popcount(m));
    idx = _mm512_add_epi32(idx, step);
  }
#else
  const float R2 = R * R * grow;
  for (; j < n; ++j) {
    const float dx = x[j] - xa, dy = y[j] - ya, dz = z[j] - za;
    float lim = R2;
    if (H) {
      const float s = Ha + H[j];
      lim = 0.25f * grow * s * s;
    }
    out[k] = static_cast<std::uint32_t>(j);
    k += dx * dx + dy * dy + dz * dz < lim ? 1 : 0;
  }
#endif
  return k;
}

}  // namespace multizoom::sph
