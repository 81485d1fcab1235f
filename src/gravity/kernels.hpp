#pragma once
// Private: the interaction kernels of the tree walk. Sources are given relative to the group
// centre in single precision (structure of arrays); each kernel sums over one list for one target
// with a branch-free loop that the compiler vectorises. Plummer softening throughout:
//   u = r^2 + eps^2, psi = u^-1/2, g1 = psi^3, g2 = 3 psi^5, g3 = 15 psi^7,
//   monopole:   a = G M g1 d,   phi = -G M psi            (d = source - target)
//   quadrupole: a += G [-(1/3) g2 Q d + (1/6) g3 (d.Q.d) d],  phi += -G (1/6) g2 (d.Q.d)
#include <cmath>
#include <cstdint>
#include <vector>

namespace multizoom::gravity::kernel {

struct Acc {
  float ax = 0, ay = 0, az = 0, pot = 0;
};

// Lists of one group walk, reused from group to group (no allocation once warm). Each list is a
// set of arrays in one buffer with a shared count, so that adding an entry is one capacity check.
class Lists {
 public:
  static constexpr int kCellFields = 10;  // x y z m q0..q5
  static constexpr int kPartFields = 4;   // x y z m
  const float* cell(int f) const { return cbuf_.data() + static_cast<std::size_t>(f) * ccap_; }
  const float* part(int f) const { return pbuf_.data() + static_cast<std::size_t>(f) * pcap_; }
  const std::uint32_t* pid() const { return pid_.data(); }
  std::size_t n_cells() const { return nc_; }
  std::size_t n_particles() const { return np_; }
  void clear() { nc_ = np_ = 0; }
  void add_particle(float x, float y, float z, float m, std::uint32_t id) {
    if (np_ == pcap_) grow_particles();
    float* b = pbuf_.data();
    b[np_] = x;
    b[pcap_ + np_] = y;
    b[2 * pcap_ + np_] = z;
    b[3 * pcap_ + np_] = m;
    pid_[np_] = id;
    ++np_;
  }
  void add_cell(float x, float y, float z, float m, const float* q) {
    if (nc_ == ccap_) grow_cells();
    float* b = cbuf_.data() + nc_;
    b[0] = x;
    b[ccap_] = y;
    b[2 * ccap_] = z;
    b[3 * ccap_] = m;
    for (int k = 0; k < 6; ++k) b[(4 + k) * ccap_] = q[k];
    ++nc_;
  }

 private:
  static void grow(std::vector<float>& buf, std::size_t& cap, std::size_t n, int fields) {
    const std::size_t ncap = cap == 0 ? 1024 : 2 * cap;
    std::vector<float> nb(ncap * static_cast<std::size_t>(fields));
    for (int f = 0; f < fields; ++f)
      std::copy(buf.begin() + static_cast<std::ptrdiff_t>(f * cap),
                buf.begin() + static_cast<std::ptrdiff_t>(f * cap + n),
                nb.begin() + static_cast<std::ptrdiff_t>(f * ncap));
    buf.swap(nb);
    cap = ncap;
  }
  void grow_cells() { grow(cbuf_, ccap_, nc_, kCellFields); }
  void grow_particles() {
    grow(pbuf_, pcap_, np_, kPartFields);
    pid_.resize(pcap_);
  }
  std::vector<float> cbuf_, pbuf_;
  std::vector<std::uint32_t> pid_;
  std::size_t ccap_ = 0, pcap_ = 0, nc_ = 0, np_ = 0;
};

// Sums both lists on the targets tx/ty/tz[0..n) (relative to the group centre) and writes
// out_ax.. (single precision, unscaled by G), with the softening `soft`. `self[k]` is the
// source-tree index of target k, masked out of the particle list (UINT32_MAX when targets are not
// sources). Compiled with -ffast-math (reciprocal square root with a Newton step, reassociated
// sums): deterministic for a given build.
struct Softening {
  bool spline = false;  // cubic spline with support h, else Plummer with eps^2 = eps2
  float eps2 = 0;
  float h = 0;
};
void group_kernel(const Lists& L, const float* tx, const float* ty, const float* tz,
                  const std::uint32_t* self, std::size_t n, const Softening& soft, bool quadrupole,
                  float* out_ax, float* out_ay, float* out_az, float* out_pot);

}  // namespace multizoom::gravity::kernel
