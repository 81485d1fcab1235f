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

}  // namespace multizoom::ics
