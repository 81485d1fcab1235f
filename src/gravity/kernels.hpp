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

// Lists of one group walk, reused from group to group (no allocation once warm).
struct Lists {
  std::vector<float> px, py, pz, pm;
  std::vector<std::uint32_t> pid;  // source index (tree order) for the self mask
  std::vector<float> cx, cy, cz, cm, q0, q1, q2, q3, q4, q5;
  void clear() {
    for (auto* v : {&px, &py, &pz, &pm, &cx, &cy, &cz, &cm, &q0, &q1, &q2, &q3, &q4, &q5}) v->clear();
    pid.clear();
  }
  void add_particle(float x, float y, float z, float m, std::uint32_t id) {
    px.push_back(x);
    py.push_back(y);
    pz.push_back(z);
    pm.push_back(m);
    pid.push_back(id);
  }
  void add_cell(float x, float y, float z, float m, const double* q) {
    cx.push_back(x);
    cy.push_back(y);
    cz.push_back(z);
    cm.push_back(m);
    q0.push_back(static_cast<float>(q[0]));
    q1.push_back(static_cast<float>(q[1]));
    q2.push_back(static_cast<float>(q[2]));
    q3.push_back(static_cast<float>(q[3]));
    q4.push_back(static_cast<float>(q[4]));
    q5.push_back(static_cast<float>(q[5]));
  }
};

// Sums both lists on the targets tx/ty/tz[0..n) (relative to the group centre) and writes
// out_ax.. (single precision, unscaled by G). `self[k]` is the source-tree index of target k, masked
// out of the particle list (UINT32_MAX when targets are not sources). Compiled with -ffast-math
// (reciprocal square root with a Newton step, reassociated sums): deterministic for a given build.
void group_kernel(const Lists& L, const float* tx, const float* ty, const float* tz,
                  const std::uint32_t* self, std::size_t n, float eps2, bool quadrupole, float* out_ax,
                  float* out_ay, float* out_az, float* out_pot);

}  // namespace multizoom::gravity::kernel
