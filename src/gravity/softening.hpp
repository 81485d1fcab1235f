#pragma once
// Private: softened pair forces in double precision for the direct-summation reference.
//   Plummer: f = (r^2 + eps^2)^-3/2,  w = -(r^2 + eps^2)^-1/2
//   spline (support h, GADGET-2 form of the Monaghan & Lattanzio 1985 kernel; Newtonian beyond h):
//     u < 1/2:  f = h^-3 (32/3 + u^2 (32 u - 192/5)),   w = h^-1 (-14/5 + u^2 (16/3 + u^2 (32/5 u -
//     48/5))) u < 1:    f = h^-3 (64/3 - 48 u + 192/5 u^2 - 32/3 u^3 - 1/15 u^-3),
//               w = h^-1 (-16/5 + 1/15 u^-1 + u^2 (32/3 + u (-16 + u (48/5 - 32/15 u))))
// with a = G m f d (d = source - target) and phi = G m w.
#include <cmath>

namespace multizoom::gravity {

inline void spline_pair(double r2, double hinv, double& f, double& w) {
  const double r = std::sqrt(r2);
  const double u = r * hinv;
  const double h3 = hinv * hinv * hinv;
  const double u2 = u * u;
  if (u < 0.5) {
    f = h3 * (32.0 / 3.0 + u2 * (32.0 * u - 192.0 / 5.0));
    w = hinv * (-14.0 / 5.0 + u2 * (16.0 / 3.0 + u2 * (32.0 / 5.0 * u - 48.0 / 5.0)));
  } else if (u < 1.0) {
    f = h3 *
        (64.0 / 3.0 - 48.0 * u + 192.0 / 5.0 * u2 - 32.0 / 3.0 * u2 * u - 1.0 / (15.0 * u2 * u));
    w = hinv * (-16.0 / 5.0 + 1.0 / (15.0 * u) +
                u2 * (32.0 / 3.0 + u * (-16.0 + u * (48.0 / 5.0 - 32.0 / 15.0 * u))));
  } else {
    const double rinv = 1.0 / r;
    f = rinv * rinv * rinv;
    w = -rinv;
  }
}

}  // namespace multizoom::gravity
