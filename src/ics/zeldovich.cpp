#include "multizoom/ics/zeldovich.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "multizoom/ics/random.hpp"

namespace multizoom::ics {

namespace {

std::size_t n_modes(int n) {
  return static_cast<std::size_t>(n) * n * (n / 2 + 1);
}

// Inverse c2r transform of modes (destroyed) into an n^3 grid, divided by n^3 (the inverse DFT).
Grid backward(std::vector<std::array<double, 2>>& modes, int n) {
  Grid out(static_cast<std::size_t>(n) * n * n);
  fftw_plan plan = fftw_plan_dft_c2r_3d(n, n, n, reinterpret_cast<fftw_complex*>(modes.data()),
                                        out.data(), FFTW_ESTIMATE);
  if (!plan) throw std::runtime_error("zeldovich: FFTW could not plan the transform");
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  return out;
}

// Standard normal deviates by Box-Muller from the reproducible uniform generator.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (have_) {
      have_ = false;
      return next_;
    }
    const double r = std::sqrt(-2.0 * std::log(rng_.uniform_open()));
    const double phi = 2.0 * std::numbers::pi * rng_.uniform();
    next_ = r * std::sin(phi);
    have_ = true;
    return r * std::cos(phi);
  }

 private:
  Random rng_;
  bool have_ = false;
  double next_ = 0;
};

inline int signed_index(int i, int n) {
  return i <= n / 2 ? i : i - n;
}

}  // namespace

GaussianField gaussian_field(int n, double box, const std::function<double(double)>& power,
                             std::uint64_t seed, double exclude_below) {
  if (n < 2 || n % 2 != 0) throw std::invalid_argument("gaussian_field: n must be even and >= 2");
  GaussianField f;
  f.n = n;
  f.box = box;
  const std::size_t cells = static_cast<std::size_t>(n) * n * n;
  Grid noise(cells);
  Normal normal(seed);
  for (double& v : noise) v = normal();
  f.modes.assign(n_modes(n), {0.0, 0.0});
  fftw_plan plan =
      fftw_plan_dft_r2c_3d(n, n, n, noise.data(), reinterpret_cast<fftw_complex*>(f.modes.data()),
                           FFTW_ESTIMATE | FFTW_PRESERVE_INPUT);
  if (!plan) throw std::runtime_error("zeldovich: FFTW could not plan the transform");
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  // <|w_k|^2> = n^3 for unit white noise; delta_k (unnormalised DFT) needs
  // <|delta_k|^2> = n^6 P / V, so multiply by sqrt(n^3 P / V).
  const double kf = 2 * std::numbers::pi / box, V = box * box * box;
  const int nh = n / 2 + 1;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < nh; ++l) {
        const int ki = signed_index(i, n), kj = signed_index(j, n);
        auto& m = f.modes[(static_cast<std::size_t>(i) * n + j) * nh + l];
        const bool nyquist = i == n / 2 || j == n / 2 || l == n / 2;
        const double k = kf * std::sqrt(double(ki) * ki + double(kj) * kj + double(l) * l);
        const double kmax = kf * std::max({std::abs(ki), std::abs(kj), l});
        if (nyquist || k == 0 || kmax < exclude_below * (1 - 1e-12)) {
          m = {0.0, 0.0};
          continue;
        }
        const double a = std::sqrt(static_cast<double>(cells) * power(k) / V);
        m[0] *= a;
        m[1] *= a;
      }
  return f;
}

Grid density(const GaussianField& f) {
  std::vector<std::array<double, 2>> m = f.modes;
  Grid g = backward(m, f.n);
  const double inv = 1.0 / (static_cast<double>(f.n) * f.n * f.n);
  for (double& v : g) v *= inv;
  return g;
}

std::array<Grid, 3> displacement(const GaussianField& f, double shift, int factor) {
  if (factor < 1) throw std::invalid_argument("displacement: factor must be >= 1");
  const int n = f.n, nh = n / 2 + 1, M = factor * n, mh = M / 2 + 1;
  const double kf = 2 * std::numbers::pi / f.box;
  const double inv = 1.0 / (static_cast<double>(n) * n * n);
  std::array<Grid, 3> out;
  for (int axis = 0; axis < 3; ++axis) {
    // Modes of the n^3 field placed in the (factor n)^3 layout (zero padding: the band-limited
    // field evaluated on the finer grid).
    std::vector<std::array<double, 2>> m(static_cast<std::size_t>(M) * M * mh, {0.0, 0.0});
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < nh; ++l) {
          const std::size_t idx = (static_cast<std::size_t>(i) * n + j) * nh + l;
          const int si = signed_index(i, n), sj = signed_index(j, n);
          const double kv[3] = {kf * si, kf * sj, kf * l};
          const double k2 = kv[0] * kv[0] + kv[1] * kv[1] + kv[2] * kv[2];
          if (k2 == 0) continue;
          // psi_k = i k / k^2 delta_k: (re, im) -> (-im, re) k_axis / k^2, times the shift's
          // phase e^{i k . s}.
          const double c = kv[axis] / k2;
          const double re = -c * f.modes[idx][1], im = c * f.modes[idx][0];
          const double ph = (kv[0] + kv[1] + kv[2]) * shift * f.box / n;
          const double cs = std::cos(ph), sn = std::sin(ph);
          const std::size_t oi = static_cast<std::size_t>((si + M) % M),
                            oj = static_cast<std::size_t>((sj + M) % M);
          m[(oi * M + oj) * mh + l] = {re * cs - im * sn, re * sn + im * cs};
        }
    out[axis] = backward(m, M);
#pragma omp parallel for schedule(static)
    for (std::size_t c = 0; c < out[axis].size(); ++c) out[axis][c] *= inv;
  }
  return out;
}

namespace {

// The field with modes mult(k) delta_k of `f` evaluated like displacement() (shift, factor).
Grid weighted(const GaussianField& f, double shift, int factor,
              const std::function<std::array<double, 2>(const double*)>& mult) {
  const int n = f.n, nh = n / 2 + 1, M = factor * n, mh = M / 2 + 1;
  const double kf = 2 * std::numbers::pi / f.box;
  std::vector<std::array<double, 2>> m(static_cast<std::size_t>(M) * M * mh, {0.0, 0.0});
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < nh; ++l) {
        const std::size_t idx = (static_cast<std::size_t>(i) * n + j) * nh + l;
        const int si = signed_index(i, n), sj = signed_index(j, n);
        const double kv[3] = {kf * si, kf * sj, kf * l};
        if (si == 0 && sj == 0 && l == 0) continue;
        const auto w = mult(kv);
        const double re = w[0] * f.modes[idx][0] - w[1] * f.modes[idx][1];
        const double im = w[0] * f.modes[idx][1] + w[1] * f.modes[idx][0];
        const double ph = (kv[0] + kv[1] + kv[2]) * shift * f.box / n;
        const double cs = std::cos(ph), sn = std::sin(ph);
        const std::size_t oi = static_cast<std::size_t>((si + M) % M),
                          oj = static_cast<std::size_t>((sj + M) % M);
        m[(oi * M + oj) * mh + l] = {re * cs - im * sn, re * sn + im * cs};
      }
  Grid out = backward(m, M);
  const double inv = 1.0 / (static_cast<double>(n) * n * n);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < out.size(); ++c) out[c] *= inv;
  return out;
}

}  // namespace

GaussianField second_order_source(const GaussianField& f) {
  const int n = f.n, M = 2 * n, mh = M / 2 + 1, nh = n / 2 + 1;
  // phi_,ij = IFFT(k_i k_j / k^2 delta_k) (psi = -grad phi, lap phi = delta) on the (2n)^3 grid
  // of points j dx / 2: products of modes below the n-grid Nyquist do not alias there.
  const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  std::array<Grid, 6> d;
  for (int p = 0; p < 6; ++p) {
    const int a = pairs[p][0], b = pairs[p][1];
    d[p] = weighted(f, -0.5, 2, [a, b](const double* k) -> std::array<double, 2> {
      return {k[a] * k[b] / (k[0] * k[0] + k[1] * k[1] + k[2] * k[2]), 0.0};
    });
  }
  Grid src(d[0].size());
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < src.size(); ++c)
    src[c] = d[0][c] * d[1][c] + d[0][c] * d[2][c] + d[1][c] * d[2][c] - d[3][c] * d[3][c] -
             d[4][c] * d[4][c] - d[5][c] * d[5][c];
  std::vector<std::array<double, 2>> sk(static_cast<std::size_t>(M) * M * mh);
  fftw_plan plan = fftw_plan_dft_r2c_3d(M, M, M, src.data(),
                                        reinterpret_cast<fftw_complex*>(sk.data()), FFTW_ESTIMATE);
  if (!plan) throw std::runtime_error("zeldovich: FFTW could not plan the transform");
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  // Back to the n^3 layout and convention (modes of the cell-centre grid, factor n^3 / M^3 and
  // the phase e^{i k . dx / 2} of the fine grid's origin), band limited like the field; the
  // returned "density" is -S_k so that displacement() gives psi2 = grad phi2, lap phi2 = S.
  GaussianField out;
  out.n = n;
  out.box = f.box;
  out.modes.assign(static_cast<std::size_t>(n) * n * nh, {0.0, 0.0});
  const double kf = 2 * std::numbers::pi / f.box, dx = f.box / n;
  const double norm = 1.0 / 8.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < nh; ++l) {
        const int si = signed_index(i, n), sj = signed_index(j, n);
        if (i == n / 2 || j == n / 2 || l == n / 2) continue;
        const std::size_t oi = static_cast<std::size_t>((si + M) % M),
                          oj = static_cast<std::size_t>((sj + M) % M);
        const auto& v = sk[(oi * M + oj) * mh + l];
        const double ph = kf * (si + sj + l) * 0.5 * dx;
        const double cs = std::cos(ph), sn = std::sin(ph);
        out.modes[(static_cast<std::size_t>(i) * n + j) * nh + l] = {
            -norm * (v[0] * cs - v[1] * sn), -norm * (v[0] * sn + v[1] * cs)};
      }
  return out;
}

}  // namespace multizoom::ics
