#include "multizoom/gravity/ewald.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>

namespace multizoom::gravity {

namespace {

constexpr double kAlpha = 2.0;
constexpr int kReal = 2;   // real-space images |n_i| <= 2 (enough for r in [-1/2, 1/2]^3)
constexpr int kRecip = 3;  // wave vectors |h_i| <= 3 with |h|^2 <= 10
constexpr int kRecipMax2 = 10;
const double kSqrtPi = std::sqrt(std::numbers::pi);

void add_sym(std::array<double, 6>& J, double c, const double* a, const double* b, double diag) {
  // J_ab += c a_a b_b + diag delta_ab (symmetric storage)
  J[0] += c * a[0] * b[0] + diag;
  J[1] += c * a[0] * b[1];
  J[2] += c * a[0] * b[2];
  J[3] += c * a[1] * b[1] + diag;
  J[4] += c * a[1] * b[2];
  J[5] += c * a[2] * b[2] + diag;
}

// Real-space term of one image at R = r - n (R > 0), optionally minus the Newtonian field.
void real_term(const double R[3], bool subtract_newton, EwaldValue& v) {
  const double r2 = R[0] * R[0] + R[1] * R[1] + R[2] * R[2];
  const double r = std::sqrt(r2);
  const double ar = kAlpha * r;
  const double ex = std::exp(-ar * ar);
  double erfc_term = std::erfc(ar);
  if (subtract_newton) erfc_term -= 1.0;  // becomes -erf(ar): smooth at r -> 0
  double q, qp, pot;
  if (subtract_newton && ar < 1e-3) {
    // Series of the n = 0 correction near the origin (x = alpha r; terms left out are O(x^6)
    // relative): potential erf(x)/r, q = (-erf(x) + 2x/sqrt(pi) exp(-x^2)) / r^3, q'/r.
    const double x2 = ar * ar, s = 2.0 / kSqrtPi;
    const double a3 = kAlpha * kAlpha * kAlpha, a5 = a3 * kAlpha * kAlpha;
    pot = s * kAlpha * (1.0 - x2 / 3.0 + x2 * x2 / 10.0);
    q = s * a3 * (-2.0 / 3.0 + 0.4 * x2 - x2 * x2 / 7.0);
    const double qp_over_r = s * a5 * (0.8 - 4.0 / 7.0 * x2);
    v.pot += pot;
    for (int a = 0; a < 3; ++a) v.f[a] -= q * R[a];
    add_sym(v.J, -qp_over_r, R, R, -q);
    return;
  }
  pot = -erfc_term / r;
  q = (erfc_term + 2.0 * ar / kSqrtPi * ex) / (r2 * r);
  qp = -3.0 * erfc_term / (r2 * r2) -
       2.0 * kAlpha / kSqrtPi * ex * (3.0 / (r2 * r) + 2.0 * kAlpha * kAlpha / r);
  v.pot += pot;
  for (int a = 0; a < 3; ++a) v.f[a] -= q * R[a];
  // d(-q R_a)/dR_b = -q delta_ab - q'(R) R_a R_b / R
  add_sym(v.J, -qp / r, R, R, -q);
}

EwaldValue sum(const std::array<double, 3>& r, bool correction) {
  EwaldValue v;
  for (int nx = -kReal; nx <= kReal; ++nx)
    for (int ny = -kReal; ny <= kReal; ++ny)
      for (int nz = -kReal; nz <= kReal; ++nz) {
        const double R[3] = {r[0] - nx, r[1] - ny, r[2] - nz};
        const bool origin = nx == 0 && ny == 0 && nz == 0;
        if (origin && !correction && R[0] == 0 && R[1] == 0 && R[2] == 0) continue;
        real_term(R, origin && correction, v);
      }
  const double pi = std::numbers::pi;
  for (int hx = -kRecip; hx <= kRecip; ++hx)
    for (int hy = -kRecip; hy <= kRecip; ++hy)
      for (int hz = -kRecip; hz <= kRecip; ++hz) {
        const int h2 = hx * hx + hy * hy + hz * hz;
        if (h2 == 0 || h2 > kRecipMax2) continue;
        const double h[3] = {double(hx), double(hy), double(hz)};
        const double w = std::exp(-pi * pi * h2 / (kAlpha * kAlpha)) / h2;
        const double phase = 2.0 * pi * (h[0] * r[0] + h[1] * r[1] + h[2] * r[2]);
        const double c = std::cos(phase), s = std::sin(phase);
        v.pot -= w / pi * c;
        for (int a = 0; a < 3; ++a) v.f[a] -= 2.0 * w * h[a] * s;
        add_sym(v.J, -4.0 * pi * w * c, h, h, 0.0);
      }
  v.pot += pi / (kAlpha * kAlpha);
  return v;
}

}  // namespace

EwaldValue ewald_exact(const std::array<double, 3>& r) {
  return sum(r, false);
}

EwaldValue ewald_correction_exact(const std::array<double, 3>& r) {
  return sum(r, true);
}

double ewald_self_potential() {
  return ewald_correction_exact({0.0, 0.0, 0.0}).pot;
}

std::filesystem::path EwaldTable::default_cache_dir() {
  if (const char* c = std::getenv("MULTIZOOM_CACHE"); c && *c) return c;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return std::filesystem::path(x) / "multizoom";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::filesystem::path(h) / ".cache/multizoom";
  return {};
}

namespace {
constexpr char kMagic[16] = "mzewald-v1";
}

bool EwaldTable::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  char magic[16] = {};
  std::int32_t n = 0;
  in.read(magic, sizeof magic);
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0 || n != n_) return false;
  const std::size_t count = data_.size();
  in.read(reinterpret_cast<char*>(data_.data()),
          static_cast<std::streamsize>(count * sizeof(float)));
  if (!in) return false;
  // Spot-check one node against the exact sum so a damaged cache is never used.
  const int i = n_ / 3, j = n_ / 5, k = n_ / 7;
  const double h = 0.5 / n_;
  const EwaldValue e = ewald_correction_exact({i * h, j * h, k * h});
  const float* d = &data_[10 * ((static_cast<std::size_t>(i) * (n_ + 1) + j) * (n_ + 1) + k)];
  return std::abs(d[0] - e.pot) < 1e-5 && std::abs(d[1] - e.f[0]) < 1e-5;
}

void EwaldTable::save(const std::filesystem::path& file) const {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  const auto tmp = file.string() + fmt::format(".tmp{}", static_cast<long>(std::rand()));
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return;  // caching is an optimisation only
    const std::int32_t n = n_;
    out.write(kMagic, sizeof kMagic);
    out.write(reinterpret_cast<const char*>(&n), sizeof n);
    out.write(reinterpret_cast<const char*>(data_.data()),
              static_cast<std::streamsize>(data_.size() * sizeof(float)));
    if (!out) {
      std::filesystem::remove(tmp, ec);
      return;
    }
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) std::filesystem::remove(tmp, ec);
}

EwaldTable::EwaldTable(int n, const std::filesystem::path& cache_dir) : n_(n) {
  const std::size_t m = static_cast<std::size_t>(n + 1);
  data_.assign(10 * m * m * m, 0.0f);
  const auto file = cache_dir.empty() ? std::filesystem::path{}
                                      : cache_dir / fmt::format("ewald_table_{}.bin", n);
  if (!file.empty() && load(file)) return;
  const double h = 0.5 / n;
  const std::ptrdiff_t total = static_cast<std::ptrdiff_t>(m * m * m);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t idx = 0; idx < total; ++idx) {
    const std::size_t i = static_cast<std::size_t>(idx) / (m * m);
    const std::size_t j = (static_cast<std::size_t>(idx) / m) % m;
    const std::size_t k = static_cast<std::size_t>(idx) % m;
    const EwaldValue e = ewald_correction_exact({i * h, j * h, k * h});
    float* d = &data_[10 * static_cast<std::size_t>(idx)];
    d[0] = static_cast<float>(e.pot);
    for (int a = 0; a < 3; ++a) d[1 + a] = static_cast<float>(e.f[a]);
    for (int a = 0; a < 6; ++a) d[4 + a] = static_cast<float>(e.J[a]);
  }
  if (!file.empty()) save(file);
}

EwaldValue EwaldTable::correction(const std::array<double, 3>& r) const {
  double s[3], u[3];
  int i0[3];
  double w[3];
  for (int a = 0; a < 3; ++a) {
    s[a] = r[a] < 0 ? -1.0 : 1.0;
    u[a] = std::min(std::abs(r[a]), 0.5) * 2.0 * n_;
    i0[a] = std::min(static_cast<int>(u[a]), n_ - 1);
    w[a] = u[a] - i0[a];
  }
  const std::size_t m = static_cast<std::size_t>(n_ + 1);
  double acc[10] = {};
  for (int c = 0; c < 8; ++c) {
    const int dx = c >> 2 & 1, dy = c >> 1 & 1, dz = c & 1;
    const double wt = (dx ? w[0] : 1 - w[0]) * (dy ? w[1] : 1 - w[1]) * (dz ? w[2] : 1 - w[2]);
    const float* d =
        &data_[10 * ((static_cast<std::size_t>(i0[0] + dx) * m + (i0[1] + dy)) * m + (i0[2] + dz))];
    for (int q = 0; q < 10; ++q) acc[q] += wt * d[q];
  }
  EwaldValue v;
  v.pot = acc[0];
  for (int a = 0; a < 3; ++a) v.f[a] = s[a] * acc[1 + a];
  v.J = {acc[4], s[0] * s[1] * acc[5], s[0] * s[2] * acc[6], acc[7], s[1] * s[2] * acc[8], acc[9]};
  return v;
}

}  // namespace multizoom::gravity
