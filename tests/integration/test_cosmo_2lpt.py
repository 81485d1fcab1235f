#!/usr/bin/env python3
"""`ic cosmo` with cosmo_ics.lpt: 2 (second-order Lagrangian perturbation theory, beyond the
paper), against numpy code written from the equations:

  x = q + D1 psi1 + D2 psi2,  psi2 = grad phi2,  lap phi2 = sum_{i<j} (phi_,ii phi_,jj - phi_,ij^2),
  psi1 = -grad phi (lap phi = delta),  D2 = -3/7 D1^2 Omega_m(a)^(-1/143),
  v = a H (f1 D1 psi1 + f2 D2 psi2) / sqrt(a),  f2 = 2 Omega_m(a)^(6/11).

The same 32^3 realisation (20 Mpc/h, z = 10 so that the second-order term is ~1% of the first)
is made with lpt 1 and lpt 2; psi1 is read from the first (x - q) / D1, psi2 computed here by FFT
(products on the 2x zero-padded grid, then band-limited to the field's modes, as documented), and
the differences of positions and velocities between the two files must equal D2 psi2 and
a H f2 D2 psi2 / sqrt(a) to 1e-6 of their largest value (both codes are exact up to rounding and
the quadrature of D1, f1).
"""

import os

import numpy as np

import common as c
from test_cosmo_ics import E, growth

N, L, Z = 32, 20.0, 10.0
OM, OL = 0.3, 0.7


def psi2_numpy(psi1):
    n = psi1.shape[0]
    m = np.fft.fftfreq(n, 1.0 / n)
    K = np.stack(np.meshgrid(m, m, m, indexing="ij"), axis=-1) * 2 * np.pi / L
    k2 = (K ** 2).sum(axis=-1)
    k2[0, 0, 0] = 1
    dk = sum(-1j * K[..., a] * np.fft.fftn(psi1[..., a]) for a in range(3))
    M = 2 * n
    s = m.astype(int) % M

    def pad(fk):
        big = np.zeros((M, M, M), complex)
        big[np.ix_(s, s, s)] = fk
        return np.real(np.fft.ifftn(big)) * 8

    d = {(a, b): pad(K[..., a] * K[..., b] / k2 * dk) for a in range(3) for b in range(a, 3)}
    S = (d[0, 0] * d[1, 1] + d[0, 0] * d[2, 2] + d[1, 1] * d[2, 2] - d[0, 1] ** 2 -
         d[0, 2] ** 2 - d[1, 2] ** 2)
    Sk = np.fft.fftn(S)[np.ix_(s, s, s)] / 8
    band = (np.abs(np.stack(np.meshgrid(m, m, m, indexing="ij"))) < n // 2).all(axis=0)
    phi2 = np.where(band, -Sk / k2, 0)
    phi2[0, 0, 0] = 0
    return np.stack([np.real(np.fft.ifftn(1j * K[..., a] * phi2)) for a in range(3)], axis=-1)


def body():
    exe, data, scratch = c.args()
    files = {}
    for lpt in (1, 2):
        cfg = c.write_config(os.path.join(scratch, f"lpt{lpt}.yaml"), {
            "output": {"file": f"lpt{lpt}.hdf5"},
            "cosmo_ics": {"n": N, "box": L, "seed": 7, "gas": False, "lpt": lpt},
            "cosmology": {"omega_m": OM, "omega_lambda": OL, "z_begin": Z}})
        c.run_ok([exe, "ic", "cosmo", cfg])
        files[lpt] = c.read_particles(os.path.join(scratch, f"lpt{lpt}.hdf5"), 1)
    a = 1 / (1 + Z)
    D, f = growth(a)
    om = OM / a ** 3 / E(a) ** 2
    D2, f2 = -3 / 7 * D ** 2 * om ** (-1 / 143), 2 * om ** (6 / 11)
    idx = files[1]["ParticleIDs"].astype(np.int64) - 1
    q = (np.stack([idx // (N * N), (idx // N) % N, idx % N], axis=1) + 0.5) * L / N
    psi1 = (((files[1]["Coordinates"] - q + L / 2) % L - L / 2) / D).reshape(N, N, N, 3)
    exp = D2 * psi2_numpy(psi1).reshape(-1, 3)
    got = (files[2]["Coordinates"] - files[1]["Coordinates"] + L / 2) % L - L / 2
    rel = np.abs(got - exp).max() / np.abs(exp).max()
    ratio = np.sqrt((exp ** 2).mean() / (D ** 2 * (psi1 ** 2).mean()))
    print(f"  rms D2 psi2 / rms D1 psi1 = {ratio:.3g}; positions: max |error| / max = {rel:.2e}")
    c.check(rel < 1e-6, f"2LPT displacement off the numpy term by {rel:.2e}")
    vexp = a * 100 * E(a) * f2 * exp / np.sqrt(a)
    vgot = files[2]["Velocities"] - files[1]["Velocities"]
    vrel = np.abs(vgot - vexp).max() / np.abs(vexp).max()
    print(f"  velocities: max |error| / max = {vrel:.2e}")
    c.check(vrel < 1e-6, f"2LPT velocity off by {vrel:.2e}")


if __name__ == "__main__":
    c.main(body)
