#!/usr/bin/env python3
"""Multi-level Zel'dovich ICs (`ic cosmo` with cosmo_ics.parent / center, the paper's section 4.1),
checked with numpy code that shares nothing with the C++ generator.

Three levels of 32^3 dark matter in a 20 Mpc/h box at z = 45 (P ~ k^-2, sigma_8 = 0.8): level 1
the periodic box, level 2 the 10 Mpc/h sub-box centred at (3, 12, 10) (it straddles x = 0: the
periodic image of the level-1 field is used), level 3 the 5 Mpc/h sub-box centred at (4, 11, 11).
psi = (x - q) / D(45) is the linear displacement (q from the particle ID, D by Heath's integral).

- Level 2 carries level 1's field exactly: psi_1 is band-limited and periodic, so numpy evaluates
  it exactly at the level-2 points by zero-padded FFT (the points sit on the half-spacing lattice
  of level 1: checked). The rest, R_2 = psi_2 - psi_1(q_2), must be periodic on the sub-box and
  hold no power in the modes level 1 already has (max |k_i| < k_Nyquist,1): limit 1e-20 of the
  target there (rounding only).
- R_2's new modes follow P(k): chi^2 of the shell powers of delta = -div R over the shells
  k_Nyquist,1 <= k < k_Nyquist,2, errors P / sqrt(modes), below dof + 4 sqrt(2 dof).
- The combined P(k) (level 1's modes, each of k-volume k_f1^3, and level 2's new modes, k_f2^3 =
  8 k_f1^3) follows the target in every shell up to the level-2 Nyquist: same chi^2 bound.
- The level-2 particles' density, CIC on the level-1 spacing over the sub-box and smoothed by a
  Gaussian of half that spacing (the level-1 resolution; two border cells left out: particles
  cross the sub-box boundary there), correlates with level 1's, treated the same way: coefficient
  > 0.95 (the issue's acceptance limit). Level 3 against level 2 likewise. Without the Gaussian
  the coefficient is ~0.94: for n = -2 the new band carries as much density variance as the
  parent's whole band, and CIC at the parent spacing passes part of it.
- Level 3: R_3 = psi_3 - psi_1 - R_2 (both exact by FFT) holds the new modes plus the error of
  the 4-point cubic interpolation of level 2's storage grid at its mid-points (amplitude error
  below 12% at the top of level 1's band, ~1% at half of it): its power in the excluded modes is
  below 1e-2 of the target there, and its new modes pass the chi^2 bound.
- Velocities on the growing mode (a H f psi D / sqrt(a), 1e-6), masses 1/8 of the parent's,
  gas at the cell corners; bad input exits 2 naming the key or the dataset.
"""

import os

import h5py
import numpy as np

import common as c
from test_cosmo_ics import growth, sigma2, E

N, L, Z = 32, 20.0, 45.0
OM, OL, OB, H = 0.3, 0.7, 0.05, 0.7
CENTERS = {2: [3.0, 12.0, 10.0], 3: [4.0, 11.0, 11.0]}


def make(exe, d, level, extra):
    cfg = c.write_config(os.path.join(d, f"level{level}.yaml"), {
        "output": {"file": f"level{level}.hdf5"},
        "cosmo_ics": dict({"n": N, "box": L, "sigma_8": 0.8, "seed": 11, "gas": False}, **extra),
        "cosmology": {"omega_m": OM, "omega_lambda": OL, "omega_b": OB, "h": H, "z_begin": Z}})
    return cfg


def level_data(path, D):
    """Lagrangian points q (top-level frame, unwrapped from the sub-box origin), psi, particles."""
    with h5py.File(path, "r") as f:
        par = dict(f["Parameters"].attrs)
    o = np.array([par["SubBoxOriginX"], par["SubBoxOriginY"], par["SubBoxOriginZ"]])
    side = par["SubBoxSide"]
    dm = c.read_particles(path, 1)
    idx = dm["ParticleIDs"].astype(np.int64) - 1
    ijk = np.stack([idx // (N * N), (idx // N) % N, idx % N], axis=1)
    q = o + (ijk + 0.5) * side / N
    disp = (dm["Coordinates"] - q + L / 2) % L - L / 2
    psi = (disp / D).reshape(N, N, N, 3)
    return o, side, q, psi, dm, par


def padded(field, factor):
    """A periodic band-limited n^3 field (values at cell centres) on the (factor n)^3 grid of
    points (1/2 + j / factor) cells, by zero padding; one array per component."""
    n = field.shape[0]
    M = factor * n
    out = []
    for a in range(3):
        fk = np.fft.fftn(field[..., a])
        big = np.zeros((M, M, M), complex)
        s = np.fft.fftfreq(n, 1.0 / n).astype(int)
        big[np.ix_(s % M, s % M, s % M)] = fk
        out.append(np.real(np.fft.ifftn(big)) * factor ** 3)
    return np.stack(out, axis=-1)


def sample(fine, origin, cell, factor, q):
    """Values of a padded field (box from `origin`, parent cell `cell`) at the points q, which must
    sit on its lattice; periodic indices."""
    M = fine.shape[0]
    j = ((q - origin) / cell - 0.5) * factor
    ji = np.rint(j)
    c.check(np.abs(j - ji).max() < 1e-6, "level points off the parent's half-spacing lattice")
    ji = ji.astype(int) % M
    return fine[ji[:, 0], ji[:, 1], ji[:, 2]]


def delta_modes(psi, side):
    """delta_k = -i k . psi_k (psi_k = FFT / n^3) on the full FFT grid, with k and integer m."""
    n = psi.shape[0]
    m = np.fft.fftfreq(n, 1.0 / n)
    MX, MY, MZ = np.meshgrid(m, m, m, indexing="ij")
    kf = 2 * np.pi / side
    dk = np.zeros((n, n, n), complex)
    for a, Ma in enumerate((MX, MY, MZ)):
        dk += -1j * kf * Ma * np.fft.fftn(psi[..., a]) / n ** 3
    return dk, np.stack([MX, MY, MZ], axis=-1), kf


def chi2_shells(pw, w, kk, P0, shells, label):
    """chi^2 of weighted shell means of the mode powers pw (weights w = k-volumes; pairs +-k both
    present, so Var = 2 sum w^2 P^2 / (sum w)^2) against the target P0 over the same modes."""
    chi2, dof = 0.0, 0
    b = np.floor(kk[1] + 0.5).astype(int)
    for s in shells:
        sel = b == s
        if not sel.any():
            continue
        W = w[sel].sum()
        meas = (pw[sel] * w[sel]).sum() / W
        exp = (P0(kk[0][sel]) * w[sel]).sum() / W
        var = 2 * (w[sel] ** 2 * P0(kk[0][sel]) ** 2).sum() / W ** 2
        chi2 += (meas - exp) ** 2 / var
        dof += 1
        print(f"  {label} shell {s}: P = {meas:.4g}, target {exp:.4g} "
              f"(+- {np.sqrt(var):.2g})")
    limit = dof + 4 * np.sqrt(2 * dof)
    print(f"  {label}: chi^2 = {chi2:.2f} for {dof} shells (limit {limit:.1f})")
    c.check(chi2 < limit, f"{label}: chi^2 {chi2:.2f} > {limit:.1f}")
    return chi2


def new_modes(R, side, kf_parent_nyq, P0, label, leak_limit):
    """R's power in the excluded modes (relative to the target there) and its new modes' chi^2."""
    dk, m, kf = delta_modes(R, side)
    pw = side ** 3 * np.abs(dk) ** 2
    kmax = kf * np.abs(m).max(axis=-1)
    kk = kf * np.sqrt((m ** 2).sum(axis=-1))
    nyq = np.abs(m).max(axis=-1) == N // 2
    excl = (kmax < kf_parent_nyq * (1 - 1e-12)) & (kk > 0)
    leak = pw[excl].sum() / P0(kk[excl]).sum()
    print(f"  {label}: power in the parent's modes / target there = {leak:.3g} "
          f"(limit {leak_limit:g})")
    c.check(leak < leak_limit, f"{label}: parent-band power {leak:.3g} >= {leak_limit:g}")
    keep = ~excl & (kk > 0) & ~nyq
    chi2_shells(pw[keep], np.ones(keep.sum()), (kk[keep], kk[keep] / kf), P0,
                range(N // 4, N // 2), label + " new modes")
    return dk, m, kf, keep


def cic_sub(x, mass, centre, side, cells):
    """Density contrast by CIC on `cells`^3 cells over the sub-box of `side` about `centre`."""
    rel = (x - centre + L / 2) % L - L / 2 + side / 2
    g = rel / (side / cells) - 0.5
    i0 = np.floor(g).astype(int)
    f = g - i0
    rho = np.zeros((cells + 2,) * 3)
    for dx in (0, 1):
        for dy in (0, 1):
            for dz in (0, 1):
                w = (f[:, 0] if dx else 1 - f[:, 0]) * (f[:, 1] if dy else 1 - f[:, 1]) * \
                    (f[:, 2] if dz else 1 - f[:, 2])
                ii = np.stack([i0[:, 0] + dx, i0[:, 1] + dy, i0[:, 2] + dz], axis=1) + 1
                ok = ((ii >= 0) & (ii < cells + 2)).all(axis=1)
                np.add.at(rho, (ii[ok, 0], ii[ok, 1], ii[ok, 2]), mass[ok] * w[ok])
    rho = rho[1:-1, 1:-1, 1:-1] / (side / cells) ** 3
    return rho


def smooth(a, sigma):
    """Separable Gaussian smoothing (sigma in cells, truncated at 3 sigma, edges repeated)."""
    r = int(np.ceil(3 * sigma))
    w = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    w /= w.sum()
    for ax in range(3):
        p = np.pad(a, [(r, r) if i == ax else (0, 0) for i in range(3)], mode="edge")
        a = sum(w[t] * np.take(p, np.arange(t, t + a.shape[ax]), axis=ax) for t in range(2 * r + 1))
    return a


def correlation(a, b, border=2):
    s = (slice(border, -border),) * 3
    a, b = a[s].ravel(), b[s].ravel()
    a, b = a / a.mean() - 1, b / b.mean() - 1
    return np.dot(a - a.mean(), b - b.mean()) / np.sqrt(((a - a.mean()) ** 2).sum() *
                                                        ((b - b.mean()) ** 2).sum())


def compare_densities(xp, mp, xc, mc, centre, side, level):
    """Parent and child densities on the parent's spacing over the child's sub-box: CIC, then a
    Gaussian of half a cell (the parent's resolution: transfer exp(-pi^2 / 8) = 0.29 at its
    Nyquist wavenumber) on both; correlation of the smoothed fields > 0.95."""
    a, b = cic_sub(xp, mp, centre, side, N // 2), cic_sub(xc, mc, centre, side, N // 2)
    raw = correlation(a, b)
    corr = correlation(smooth(a, 0.5), smooth(b, 0.5))
    print(f"  level {level} vs level {level - 1} density at the level-{level - 1} spacing: "
          f"correlation {corr:.4f} smoothed (limit 0.95), {raw:.4f} CIC only")
    c.check(corr > 0.95, f"level-{level} density correlates {corr:.4f} <= 0.95 with its parent's")


def body():
    exe, data, scratch = c.args()
    a = 1 / (1 + Z)
    D, f = growth(a)
    amp = 0.8 ** 2 / sigma2(lambda k: k ** -2.0)
    P0 = lambda k: amp * np.asarray(k, float) ** -2.0
    cfg = {1: make(exe, scratch, 1, {})}
    cfg[2] = make(exe, scratch, 2, {"parent": "level1.hdf5", "center": CENTERS[2]})
    cfg[3] = make(exe, scratch, 3, {"parent": "level2.hdf5", "center": CENTERS[3]})
    for lv in (1, 2, 3):
        r = c.run_ok([exe, "ic", "cosmo", cfg[lv]])
        print(f"level {lv}: {r.wall:.2f} s")
    lv = {k: level_data(os.path.join(scratch, f"level{k}.hdf5"), D) for k in (1, 2, 3)}
    d1 = L / N
    # Level 2 against the exact level-1 field.
    o2, side2, q2, psi2, dm2, par2 = lv[2]
    c.check(abs(side2 - L / 2) < 1e-12 and par2["ZoomLevel"] == 2, "level-2 sub-box side / level")
    fine1 = padded(lv[1][3], 2)
    R2 = psi2 - sample(fine1, np.zeros(3), d1, 2, q2).reshape(N, N, N, 3)
    k_nyq1 = np.pi / d1
    dk2, m2, kf2, keep2 = new_modes(R2, side2, k_nyq1, P0, "level 2", 1e-20)
    # Combined spectrum: level 1's modes and level 2's new ones, shells in units of k_f2.
    dk1, m1, kf1 = delta_modes(lv[1][3], L)
    nyq1 = np.abs(m1).max(axis=-1) == N // 2
    kk1 = kf1 * np.sqrt((m1 ** 2).sum(axis=-1))
    ok1 = (kk1 > 0) & ~nyq1
    kk2 = kf2 * np.sqrt((m2 ** 2).sum(axis=-1))
    pw = np.concatenate([L ** 3 * np.abs(dk1[ok1]) ** 2, side2 ** 3 * np.abs(dk2[keep2]) ** 2])
    kk = np.concatenate([kk1[ok1], kk2[keep2]])
    w = np.concatenate([np.full(ok1.sum(), kf1 ** 3), np.full(keep2.sum(), kf2 ** 3)])
    chi2_shells(pw, w, (kk, kk / kf2), P0, range(1, N // 2), "combined levels 1 + 2")
    # Densities at the parent's resolution.
    x1, m_1 = lv[1][4]["Coordinates"], lv[1][4]["Masses"]
    compare_densities(x1, m_1, dm2["Coordinates"], dm2["Masses"], o2 + side2 / 2, side2, 2)
    c.check(np.allclose(dm2["Masses"], m_1[0] / 8, rtol=1e-12), "level-2 masses: 1/8 of level 1")
    Ha = 100 * E(a)
    vexp = a * Ha * f * D * psi2.reshape(-1, 3) / np.sqrt(a)
    err = np.abs(dm2["Velocities"] - vexp).max() / np.abs(vexp).max()
    print(f"  level 2: velocities vs a H f D psi / sqrt(a): max relative {err:.2e}")
    c.check(err < 1e-6, f"level-2 velocities off the growing mode by {err:.2e}")
    # Level 3: psi_1 + R_2 exactly (both periodic and band-limited on their boxes).
    o3, side3, q3, psi3, dm3, par3 = lv[3]
    c.check(abs(side3 - L / 4) < 1e-12, "level-3 sub-box side")
    fine1b = padded(lv[1][3], 4)
    fineR2 = padded(R2, 2)
    R3 = psi3 - (sample(fine1b, np.zeros(3), d1, 4, q3) +
                 sample(fineR2, o2, side2 / N, 2, q3)).reshape(N, N, N, 3)
    new_modes(R3, side3, np.pi / (side2 / N), P0, "level 3", 1e-2)
    compare_densities(dm2["Coordinates"], dm2["Masses"], dm3["Coordinates"], dm3["Masses"],
                      o3 + side3 / 2, side3, 3)
    with h5py.File(os.path.join(scratch, "level3.hdf5"), "r") as h:
        g = h["Displacement"]
        c.check(g["Grid"].shape == ((2 * N) ** 3, 3) and g.attrs["Level"][0] == 3 and
                g.attrs["Periodic"][0] == 0, "/Displacement/Grid layout")
    # Gas at level 2: the cell corners, masses omega_b of the cell.
    gcfg = make(exe, scratch, 4, {"parent": "level1.hdf5", "center": CENTERS[2], "gas": True,
                                  "store_displacement": False})
    c.run_ok([exe, "ic", "cosmo", gcfg])
    with h5py.File(os.path.join(scratch, "level4.hdf5"), "r") as h:
        c.check("Displacement" not in h and h["PartType0/Coordinates"].shape == (N ** 3, 3),
                "gas level without /Displacement")
    # Bad input: exit 2 naming the key or the dataset.
    nod = make(exe, scratch, 5, {"store_displacement": False})
    c.run_ok([exe, "ic", "cosmo", nod])
    for label, extra, word in (
            ("no grid in the parent", {"parent": "level5.hdf5", "center": [5, 5, 5]},
             "/Displacement"),
            ("no centre", {"parent": "level1.hdf5"}, "cosmo_ics.center"),
            ("centre without parent", {"center": [5, 5, 5]}, "cosmo_ics.center"),
            ("outside level 2", {"parent": "level2.hdf5", "center": [9.0, 12.0, 10.0]},
             "cosmo_ics.center"),
            ("other n", {"parent": "level1.hdf5", "center": [5, 5, 5], "n": 16}, "cosmo_ics.n"),
            ("missing parent", {"parent": "nothere.hdf5", "center": [5, 5, 5]}, "nothere.hdf5")):
        bad = make(exe, scratch, 6, extra)
        r = c.run([exe, "ic", "cosmo", bad])
        print(f"  {label}: exit {r.rc}: {r.err.strip().splitlines()[-1] if r.err else ''}")
        c.check(r.rc == 2 and word in r.err, f"{label}: expected exit 2 naming {word}\n" +
                r.describe())


if __name__ == "__main__":
    c.main(body)
