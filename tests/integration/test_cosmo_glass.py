#!/usr/bin/env python3
"""`ic cosmo` on a tiled glass (cosmo_ics.glass, glass_tiles), checked with numpy.

A 16^3 glass (`multizoom ic glass`, 3 relaxation steps) tiled 2 x 2 x 2 over a 20 Mpc/h box gives
32768 dark-matter particles; the displacement field is the 32^3 realisation of P ~ k^-2
(sigma_8 = 0.8) interpolated (tricubic) to the glass points. At z = 20 (D = 0.0627: the density
contrast at the particle spacing stays ~0.2, so the CIC power of the displaced particles is the
linear one to a few per cent):
- every particle's displacement from its glass point (rebuilt here by tiling the glass file in
  the documented order) is on the growing mode: velocities a H f (x - q) / sqrt(a) to 1e-6;
- the CIC power (64^3, window deconvolved, as in test_cosmo_ics.py) minus the power of the
  undisplaced tiled glass measured the same way (the glass's own residual fluctuations, which
  are not cosmological) matches D^2 P(k) over k < k_Nyquist / 2 of the field grid: chi^2 with
  cosmic-variance errors below dof + 4 sqrt(2 dof) (the bound of test_cosmo_ics.py);
- masses omega_m rho_crit L^3 / N; a glass with cosmo_ics.parent or a missing glass file exits 2.
"""

import os

import numpy as np

import common as c
from test_cosmo_ics import E, cic_power, growth, sigma2

N, L, Z, TILES, NG = 32, 20.0, 20.0, 2, 16
OM, OL, OB, H = 0.3, 0.7, 0.05, 0.7


def shells(pos, n):
    P, kk, b, weight = cic_power(pos, 2 * n, L)
    out = []
    for s in range(n // 4):
        sel = b == s
        out.append(((P[sel] * weight[sel]).sum() / weight[sel].sum(), kk[sel], weight[sel]))
    return out


def body():
    exe, data, scratch = c.args()
    gcfg = c.write_config(os.path.join(scratch, "glass.yaml"), {
        "output": {"file": "glass.hdf5"}, "glass": {"n_side": NG, "max_steps": 3}})
    c.run_ok([exe, "ic", "glass", gcfg])
    cfg = c.write_config(os.path.join(scratch, "ic.yaml"), {
        "output": {"file": "ics.hdf5"},
        "cosmo_ics": {"n": N, "box": L, "sigma_8": 0.8, "seed": 11, "gas": False,
                      "glass": "glass.hdf5", "glass_tiles": TILES},
        "cosmology": {"omega_m": OM, "omega_lambda": OL, "omega_b": OB, "h": H, "z_begin": Z}})
    c.run_ok([exe, "ic", "cosmo", cfg])
    a = 1 / (1 + Z)
    D, f = growth(a)
    amp = 0.8 ** 2 / sigma2(lambda k: k ** -2.0)
    glass = c.read_particles(os.path.join(scratch, "glass.hdf5"), 1)["Coordinates"]
    gl = c.header(os.path.join(scratch, "glass.hdf5"))["BoxSize"]
    side = L / TILES
    t = np.arange(TILES ** 3)
    tt = np.stack([t // TILES ** 2, (t // TILES) % TILES, t % TILES], axis=1)
    q = ((tt[:, None, :] + glass[None, :, :] / gl) * side).reshape(-1, 3)
    dm = c.read_particles(os.path.join(scratch, "ics.hdf5"), 1)
    c.check(len(dm["ParticleIDs"]) == len(q), "particle count: tiles^3 times the glass")
    disp = (dm["Coordinates"] - q + L / 2) % L - L / 2
    rms = np.sqrt((disp ** 2).mean())
    print(f"  rms displacement {rms:.4f} Mpc/h ({rms / (L / N):.3f} field cells)")
    vexp = a * 100 * E(a) * f * disp / np.sqrt(a)
    err = np.abs(dm["Velocities"] - vexp).max() / np.abs(vexp).max()
    print(f"  velocities vs a H f (x - q) / sqrt(a): max relative {err:.2e}")
    c.check(err < 1e-6, f"velocities off the growing mode by {err:.2e}")
    rho_crit = 3 * 100.0 ** 2 / (8 * np.pi * 43.0091727)
    c.check(np.allclose(dm["Masses"], OM * rho_crit * L ** 3 / len(q), rtol=2e-4), "masses")
    meas, base = shells(dm["Coordinates"], N), shells(q % L, N)
    kf = 2 * np.pi / L
    chi2, dof = 0.0, 0
    for s, ((pm, kk, w), (pg, _, _)) in enumerate(zip(meas, base)):
        modes = w.sum()
        expect = (D ** 2 * amp * (kk * kf) ** -2.0 * w).sum() / modes
        chi2 += (pm - pg - expect) ** 2 / (expect ** 2 / modes)
        dof += 1
        print(f"  k = {(s + 1) * kf:.3f}: P - P_glass = {pm - pg:.4g} (glass {pg:.2g}), "
              f"expected {expect:.4g} ({modes:.0f} modes)")
    limit = dof + 4 * np.sqrt(2 * dof)
    print(f"  glass base: chi^2 = {chi2:.2f} for {dof} shells (limit {limit:.1f})")
    c.check(chi2 < limit, f"glass base: P(k) chi^2 {chi2:.2f} > {limit:.1f}")
    # Bad input: a glass for a deeper level, a missing glass file (exit 2 naming key / file).
    for extra, word in (({"glass": "glass.hdf5", "parent": "ics.hdf5", "center": [5, 5, 5]},
                         "cosmo_ics.glass"), ({"glass": "none.hdf5"}, "none.hdf5")):
        bad = c.write_config(os.path.join(scratch, "bad.yaml"), {
            "output": {"file": "bad.hdf5"}, "cosmo_ics": dict({"n": N, "box": L}, **extra),
            "cosmology": {"z_begin": Z}})
        r = c.run([exe, "ic", "cosmo", bad])
        c.check(r.rc == 2 and word in r.err, f"expected exit 2 naming {word}\n" + r.describe())


if __name__ == "__main__":
    c.main(body)
