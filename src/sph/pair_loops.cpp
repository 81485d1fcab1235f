#include "pair_loops.hpp"

#include <algorithm>
#include <cmath>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace multizoom::sph {

namespace {

// Lane operations shared by the scalar loops (T = double, masks bool) and the AVX-512 force loop
// (T = __m512d, masks __mmask8): one body of pair arithmetic serves both. GCC's vector types take
// the ordinary arithmetic operators, a scalar operand being broadcast.
inline double vsqrt(double x) {
  return std::sqrt(x);
}
inline double vmin(double a, double b) {
  return std::min(a, b);
}
inline double vmax(double a, double b) {
  return std::max(a, b);
}
inline bool lt(double a, double b) {
  return a < b;
}
inline bool le(double a, double b) {
  return a <= b;
}
inline bool both(bool a, bool b) {
  return a && b;
}
inline double pick(bool m, double a, double b) {
  return m ? a : b;
}
template <class T>
inline T splat(double v);
template <>
inline double splat<double>(double v) {
  return v;
}
#if defined(__AVX512F__)
// (Masked forms with explicit sources: GCC 12 warns on the plain ones, built on undefined vectors.)
using V8 = __m512d;
inline V8 vsqrt(V8 x) {
  return _mm512_mask_sqrt_pd(x, 0xff, x);
}
inline V8 vmin(V8 a, V8 b) {
  return _mm512_mask_min_pd(a, 0xff, a, b);
}
inline V8 vmax(V8 a, V8 b) {
  return _mm512_mask_max_pd(a, 0xff, a, b);
}
inline __mmask8 lt(V8 a, V8 b) {
  return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ);
}
inline __mmask8 le(V8 a, V8 b) {
  return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ);
}
inline __mmask8 both(__mmask8 a, __mmask8 b) {
  return static_cast<__mmask8>(a & b);
}
inline V8 pick(__mmask8 m, V8 a, V8 b) {
  return _mm512_mask_blend_pd(m, b, a);
}
template <>
inline V8 splat<V8>(double v) {
  return _mm512_set1_pd(v);
}
// Sum and maximum of the lanes, in lane order.
inline double hsum(V8 x) {
  alignas(64) double l[8];
  _mm512_store_pd(l, x);
  return ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]));
}
inline double hmax(V8 x) {
  alignas(64) double l[8];
  _mm512_store_pd(l, x);
  return *std::max_element(l, l + 8);
}
// The shuffles of the transpositions: within 128-bit lanes (lo, hi), then of 128-bit lanes (even:
// lanes 0 and 2 of each operand, odd: lanes 1 and 3).
inline V8 lo(V8 x, V8 y) {
  return _mm512_mask_unpacklo_pd(x, 0xff, x, y);
}
inline V8 hi(V8 x, V8 y) {
  return _mm512_mask_unpackhi_pd(x, 0xff, x, y);
}
inline V8 even(V8 x, V8 y) {
  return _mm512_mask_shuffle_f64x2(x, 0xff, x, y, 0x88);
}
inline V8 odd(V8 x, V8 y) {
  return _mm512_mask_shuffle_f64x2(x, 0xff, x, y, 0xdd);
}
// The records pm[sel[0..8)] transposed into fields, lane l holding record sel[l]: records l and
// l + 2 go to the halves of one vector, so that the two shuffle levels give the lanes in order
// (eight 32-byte loads: cheaper than four gathers).
inline void load_positions(const PosMass* pm, const std::uint32_t* sel, V8& x, V8& y, V8& z,
                           V8& m) {
  const V8 zero = _mm512_setzero_pd();
  auto two = [&](int l) {
    const V8 low = _mm512_maskz_insertf64x4(0xff, zero, _mm256_load_pd(&pm[sel[l]].x), 0);
    return _mm512_mask_insertf64x4(low, 0xff, low, _mm256_load_pd(&pm[sel[l + 2]].x), 1);
  };
  const V8 p0 = two(0), p1 = two(1), p2 = two(4), p3 = two(5);
  const V8 q0 = lo(p0, p1), q1 = hi(p0, p1), q2 = lo(p2, p3), q3 = hi(p2, p3);
  x = even(q0, q2);
  y = even(q1, q3);
  z = odd(q0, q2);
  m = odd(q1, q3);
}
#endif

// Branch-free w(q) and dw/dq for q in [0, 1) (callers mask q >= 1).
template <KernelType K, class T>
inline T w_of(T q) {
  const T a = 1.0 - q;
  if constexpr (K == KernelType::CubicSpline) {
    const T inner = 1.0 - 6.0 * q * q + 6.0 * q * q * q, outer = 2.0 * a * a * a;
    return pick(le(q, splat<T>(0.5)), inner, outer);
  } else if constexpr (K == KernelType::WendlandC2) {
    return a * a * a * a * (1.0 + 4.0 * q);
  } else {
    const T a3 = a * a * a;
    return a3 * a3 * (1.0 + 6.0 * q + 35.0 / 3.0 * q * q);
  }
}

template <KernelType K, class T>
inline T dw_of(T q) {
  const T a = 1.0 - q;
  if constexpr (K == KernelType::CubicSpline) {
    const T inner = -12.0 * q + 18.0 * q * q, outer = -6.0 * a * a;
    return pick(le(q, splat<T>(0.5)), inner, outer);
  } else if constexpr (K == KernelType::WendlandC2) {
    return -20.0 * q * a * a * a;
  } else {
    const T a5 = a * a * a * a * a;
    return -56.0 / 3.0 * q * a5 * (1.0 + 5.0 * q);
  }
}

template <KernelType K>
KernelSums density_sums_k(const double* r2, const double* m, std::size_t n, double H) {
  const double invH = 1.0 / H, H2 = H * H;
  std::size_t j0 = 0;
#if defined(__AVX512F__)
  // Eight entries at a time with the sums in registers (GCC's `omp simd` version below kept its
  // masked reduction vectors on the stack: a third of the loop's time went to reloading them).
  const V8 zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  V8 vw = zero, vdw = zero, vmw = zero, vcnt = zero;
  for (; j0 + 8 <= n; j0 += 8) {
    const V8 d2 = _mm512_loadu_pd(r2 + j0);
    const __mmask8 in = lt(d2, splat<V8>(H2));
    const V8 q = vmin(vsqrt(d2) * invH, one);
    const V8 w = w_of<K>(q), dw = dw_of<K>(q);
    vw = _mm512_mask_add_pd(vw, in, vw, w);
    vdw = _mm512_mask_sub_pd(vdw, in, vdw, dw * q);
    vmw = _mm512_mask3_fmadd_pd(w, _mm512_loadu_pd(m + j0), vmw, in);
    vcnt = _mm512_mask_add_pd(vcnt, in, vcnt, one);
  }
  double sw = hsum(vw), sdw = hsum(vdw), smw = hsum(vmw), cnt = hsum(vcnt);
#else
  double sw = 0, sdw = 0, smw = 0, cnt = 0;
#endif
  // The remainder (or the whole list without AVX-512).
#pragma omp simd reduction(+ : sw, sdw, smw, cnt)
  for (std::size_t j = j0; j < n; ++j) {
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

// The loop invariants of one target's force sums.
struct ForceConsts {
  double sigma, alpha, beta, hubble_a2, fac_mu;
  bool asym;
};

// Adds the pair terms of target a against neighbours b (lane values; forces.hpp has the
// equations) to the lane sums sax, say, saz, sdu and the lane maximum svsig. Co: comoving
// variables; without it the non-comoving scheme. Pairs outside r < (H_a + H_b) / 2, or at r = 0,
// add nothing.
template <KernelType K, bool Co, class T>
inline void pair_terms(const ForceTarget& a, const ForceConsts& k, T bx, T by, T bz, T bm, T bH,
                       T bvx, T bvy, T bvz, T bpr, T bc, T brho, T bfb, T& sax, T& say, T& saz,
                       T& sdu, T& svsig) {
  const T dx = a.x - bx, dy = a.y - by, dz = a.z - bz;
  const T r2 = dx * dx + dy * dy + dz * dz;
  const T Hab = 0.5 * (a.s.H + bH);
  const auto in = both(lt(r2, Hab * Hab), lt(splat<T>(0.0), r2));
  const T r = vsqrt(vmax(r2, splat<T>(1e-300)));
  const T invr = 1.0 / r, invH = 1.0 / Hab;
  const T q = vmin(r * invH, splat<T>(1.0));
  const T invH2 = invH * invH;
  const T dWdr = k.sigma * invH2 * invH2 * dw_of<K>(q);
  const T dvx = a.s.vx - bvx, dvy = a.s.vy - bvy, dvz = a.s.vz - bvz;
  const T vr = dvx * dx + dvy * dy + dvz * dz;
  const T h = 0.5 * Hab;
  T vrc = vr;  // the approach speed the viscosity sees
  if constexpr (Co) vrc = vr + k.hubble_a2 * r2;
  T mu = pick(lt(vrc, splat<T>(0.0)), h * vrc / (r2 + 0.01 * h * h), splat<T>(0.0));
  if constexpr (Co) mu = mu * k.fac_mu;
  const T cab = 0.5 * (a.s.c + bc);
  const T rhoab = 0.5 * (a.s.rho + brho);
  const T visc = (-k.alpha * cab * mu + k.beta * mu * mu) / rhoab * (0.5 * (a.s.fb + bfb));
  const T zero = splat<T>(0.0);
  const T f = pick(in, bm * (a.s.pr + bpr + visc) * dWdr * invr, zero);
  sax = sax - f * dx;
  say = say - f * dy;
  saz = saz - f * dz;
  if constexpr (Co) {
    const T mg = pick(in, bm * dWdr * invr, zero);
    sdu = sdu + (k.asym ? mg * (a.s.pr * vr + 0.5 * visc * vrc)
                        : 0.5 * mg * ((a.s.pr + bpr) * vr + visc * vrc));
    const T vs = a.s.c + bc - 3.0 * vmin(zero, k.fac_mu * vrc * invr);
    svsig = vmax(svsig, pick(in, vs, zero));
  } else {
    const T fa = pick(in, bm * (a.s.pr + 0.5 * visc) * dWdr * invr, zero);
    sdu = sdu + (k.asym ? fa * vr : 0.5 * f * vr);
    const T vs = a.s.c + bc - 3.0 * vmin(zero, vr * invr);
    svsig = vmax(svsig, pick(in, vs, zero));
  }
}

template <KernelType K, bool Co>
ForceSums force_sums_k(const ForceParams& prm, const ForceTarget& ta, const ForceCandidates& b,
                       const std::uint32_t* sel) {
  // Loop invariants as locals: GCC 12 does not vectorise the loop when it reads them through the
  // references (it cannot hoist the loads past the simd reduction arrays).
  const ForceConsts k{
      kernel_sigma(K),        prm.alpha,           prm.beta,
      prm.comoving.hubble_a2, prm.comoving.fac_mu, prm.energy == EnergyEquation::Asymmetric};
  const ForceTarget a = ta;
#if defined(__AVX512F__)
  // Eight pairs at a time (b.n is a multiple of kPairPad = 8): the candidates' positions and
  // masses by load_positions, their states as eight cache-line loads transposed into fields
  // (cheaper than gathers: four gathers of the positions and masses took 30 % of the loop).
  // Masked forms, as above.
  const V8 zero = _mm512_setzero_pd();
  V8 ax = zero, ay = zero, az = zero, du = zero, vsig = _mm512_set1_pd(a.s.c);
  for (std::size_t i = 0; i < b.n; i += 8) {
    V8 bx, by, bz, bm;
    load_positions(b.pm, sel + i, bx, by, bz, bm);
    V8 r[8];
    for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(&b.s[b.idx[sel[i + l]]].H);
    // r[l] holds candidate l's fields 0..7; t, u: the two shuffle levels of the transposition.
    const V8 t0 = lo(r[0], r[1]), t1 = hi(r[0], r[1]), t2 = lo(r[2], r[3]), t3 = hi(r[2], r[3]);
    const V8 t4 = lo(r[4], r[5]), t5 = hi(r[4], r[5]), t6 = lo(r[6], r[7]), t7 = hi(r[6], r[7]);
    const V8 u0 = even(t0, t2), u1 = even(t1, t3), u2 = odd(t0, t2), u3 = odd(t1, t3);
    const V8 u4 = even(t4, t6), u5 = even(t5, t7), u6 = odd(t4, t6), u7 = odd(t5, t7);
    pair_terms<K, Co, V8>(a, k, bx, by, bz, bm, even(u0, u4), even(u1, u5), even(u2, u6),
                          even(u3, u7), odd(u0, u4), odd(u1, u5), odd(u2, u6), odd(u3, u7), ax, ay,
                          az, du, vsig);
  }
  return {hsum(ax), hsum(ay), hsum(az), hsum(du), hmax(vsig)};
#else
  double ax = 0, ay = 0, az = 0, du = 0, vsig = a.s.c;
#pragma omp simd reduction(+ : ax, ay, az, du) reduction(max : vsig)
  for (std::size_t i = 0; i < b.n; ++i) {
    const std::size_t j = sel[i];
    const ForceState& s = b.s[b.idx[j]];
    pair_terms<K, Co, double>(a, k, b.pm[j].x, b.pm[j].y, b.pm[j].z, b.pm[j].m, s.H, s.vx, s.vy,
                              s.vz, s.pr, s.c, s.rho, s.fb, ax, ay, az, du, vsig);
  }
  return {ax, ay, az, du, vsig};
#endif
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

std::size_t pair_list(const PosMass* pm, std::uint32_t* sel, std::size_t n, double xa, double ya,
                      double za, double* r2, double* m) {
  const std::size_t np = (n + kPairPad - 1) / kPairPad * kPairPad;
  if (n == 0) return 0;
  std::size_t k = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
  // Eight entries at a time (load_positions), the tail past n read from record 0 and replaced by
  // sentinels.
  for (std::size_t i = n; i < np; ++i) sel[i] = 0;
  const V8 far = _mm512_set1_pd(kSentinelR2);
  for (; k < np; k += 8) {
    V8 x, y, z, mass;
    load_positions(pm, sel + k, x, y, z, mass);
    const V8 dx = x - xa, dy = y - ya, dz = z - za;
    const std::size_t left = n - std::min(n, k);
    const __mmask8 live =
        left >= 8 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << left) - 1u);
    _mm512_storeu_pd(r2 + k, _mm512_mask_blend_pd(live, far, dx * dx + dy * dy + dz * dz));
    _mm512_storeu_pd(m + k, _mm512_maskz_mov_pd(live, mass));
  }
#else
  for (; k < n; ++k) {
    const PosMass& c = pm[sel[k]];
    const double dx = c.x - xa, dy = c.y - ya, dz = c.z - za;
    r2[k] = dx * dx + dy * dy + dz * dz;
    m[k] = c.m;
  }
  for (; k < np; ++k) {
    r2[k] = kSentinelR2;
    m[k] = 0.0;
  }
#endif
  return np;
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
