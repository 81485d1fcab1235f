#!/usr/bin/env python3
"""Sedov-Taylor blast (issue 4 acceptance): E = 1 into the 32 particles nearest the centre of a cold
uniform lattice (rho = 1, u = 1e-6) in the unit periodic box, SPH only (M4 kernel,
Monaghan viscosity alpha = 1, beta = 2, the default (asymmetric) energy equation: the symmetric one
drives the cold neighbours of the hot particles below u = 0 and the clamp creates energy, 3.8% at
25 neighbours on a glass, docs/sph.md; every mode checks that the clamp created nothing: the
timeline's E_clamp stays below 1e-6 of E).

Modes (the first ARG):
- `acceptance` (label long, ~1 min on two shared cores): the issue's 40^3 lattice to t = 0.05,
  64 neighbours and Courant steps (time.courant 0.2, at most 1e-3; 136 steps). With the paper's
  25 neighbours the shock lags (0.915 R at fixed dt = 1e-4: the heated particles keep 21% of E at
  t = 0.05, 5.7% in the similarity solution), as the Sod tube needs 100 neighbours on lattices.
  The acceptance limits, unchanged: the peak of the binned radial density profile (shells of
  0.0125, half the lattice spacing) within 7% of R = 1.15167 (E t^2 / rho)^(1/5), with
  xi0 = 1.15167 recomputed here from the similarity ODEs (multizoom_analysis.sedov); the peak
  density above twice the ambient one (the analytic jump is 4; SPH smooths it over ~2 H); the total
  energy conserved to 1%. Measured: 0.953 R, 2.28, 6.9e-4.
- `quick` (default set, ~10-60 s): a 24^3 lattice with the paper's 25 neighbours, fixed
  dt = 3.6e-4 (Courant number 0.21 at the start), to t = 0.05: the problem at 0.6 times the resolution. Measured there:
  peak at 0.841 R, peak / ambient density 2.43, energy to 6.4e-4 (at 40^3 with 25 neighbours:
  0.915 R, 2.78, 6.4e-4;
  the lag of the shock shrinks about linearly with the lattice spacing, see
  examples/sedov/README.md). Limits: the peak within 20% of R, the density jump above 2 (the
  acceptance figure itself), energy to 5e-3 (8 times the measured error, which comes from the
  KDK steps of the first hot phase): these catch a regression of the solver or the ICs at this
  resolution; they are not the acceptance.
- `glass` (default set, ~30 s): issue 14's case, the same blast on a 40^3 glass (multizoom ic
  glass, the 32 particles nearest the centre heated) with the paper's 25 neighbours and Courant
  0.2, the default energy equation. Energy limit 2e-3 (measured 5.5e-4, the KDK error of the
  first hot steps); the symmetric form ends this run 3.8% above its initial energy, of which its
  E_clamp column accounts 3.85%. The shock position on a glass with 25 neighbours lags as on the
  lattice: limit 15% of R (measured 0.919 R), density jump above 2 (measured 2.63).
Also checked in all: xi0 = 1.15167 to 1e-4 (the reference is right), the blast is spherical
(the peak radius of each octant of the box agrees with the whole one to 2 bins) and the momentum
stays zero (1e-10 of sum m|v|; measured 5e-16).
"""

import os
import sys

import h5py
import numpy as np

import common as c
from multizoom_analysis import sedov

MODES = {
    # n, dt, peak-radius tolerance, minimum peak / ambient density, energy tolerance
    # (the acceptance run: 64 neighbours and Courant steps C = 0.2 up to dt = 1e-3; quick: the
    # paper's 25 neighbours, fixed step)
    "acceptance": dict(n=40, dt=1.0e-3, courant=0.2, ngb=64, r_tol=0.07, jump=2.0, e_tol=0.01),
    "quick": dict(n=24, dt=3.6e-4, courant=0.0, ngb=25, r_tol=0.20, jump=2.0, e_tol=5e-3),
    "glass": dict(n=40, dt=1.0e-3, courant=0.2, ngb=25, r_tol=0.15, jump=2.0, e_tol=2e-3,
                  glass=True),
}
T_END = 0.05


def body():
    exe, _, scratch = c.args()
    mode = sys.argv[4] if len(sys.argv) > 4 else "quick"
    prm = MODES[mode]
    xi = sedov.xi0(5.0 / 3.0)
    print(f"xi0 from the similarity ODEs: {xi:.6f}")
    c.check(abs(xi - 1.15167) < 1e-4, f"xi0 = {xi} (expected 1.15167)")
    if prm.get("glass"):
        n3 = prm["n"] ** 3
        ic = c.write_config(os.path.join(scratch, "ic.yaml"), {
            "output": {"file": "ics.hdf5"},
            "glass": {"n_side": prm["n"], "box": 1.0, "mass": 1.0, "species": "gas", "u": 1e-6}})
        c.run_ok([exe, "ic", "glass", ic])
        with h5py.File(os.path.join(scratch, "ics.hdf5"), "r+") as f:
            g = f["PartType0"]
            x = g["Coordinates"][...]
            m = g["Masses"][...] if "Masses" in g else np.full(n3, 1.0 / n3)
            u = np.full(n3, 1e-6)
            hot = np.argsort(np.sum((x - 0.5) ** 2, axis=1), kind="stable")[:32]
            u[hot] = 1.0 / np.sum(m[hot])  # E = 1 in the 32 nearest the centre
            if "InternalEnergy" in g:
                del g["InternalEnergy"]
            g["InternalEnergy"] = u
    else:
        ic = c.write_config(os.path.join(scratch, "ic.yaml"), {
            "output": {"file": "ics.hdf5"},
            "sedov": {"n": prm["n"], "size": 1.0, "density": 1.0, "energy": 1.0, "heated": 32,
                      "u_background": 1e-6}})
        c.run_ok([exe, "ic", "sedov", ic])
    cfg = c.write_config(os.path.join(scratch, "run.yaml"), {
        "ics": {"file": "ics.hdf5"},
        "box": {"periodic": True},
        "time": {"begin": 0.0, "end": T_END, "dt": prm["dt"], "courant": prm["courant"]},
        "output": {"dir": "out", "times": [T_END]},
        "gravity": {"enabled": False},
        "hydro": {"gamma": 5.0 / 3.0, "neighbours": prm["ngb"], "alpha": 1.0, "beta": 2.0},
        "checkpoint": {"every_steps": 100000},
        "threads": 2,
    })
    r = c.run_ok([exe, "run", cfg], timeout=3600)
    print(f"run: {r.wall:.1f} s")
    out = os.path.join(scratch, "out")
    with h5py.File(os.path.join(out, "snapshot_0000.hdf5"), "r") as f:
        t = float(f["Header"].attrs["Time"])
        g = f["PartType0"]
        pos, rho = g["Coordinates"][:], g["Density"][:]
    c.check(abs(t - T_END) < 1e-12, f"snapshot at t = {t}")
    fig = sedov.blast_figures(pos, rho, 1.0, t)
    ratio = fig["r_peak"] / fig["R_shock"]
    jump = fig["rho_peak"] / fig["rho_ambient"]
    _, dE_t, dp = c.conservation(os.path.join(out, "timeline.csv"))
    dE = dE_t.max()
    _, _, tl = c.read_timeline(os.path.join(out, "timeline.csv"))
    clamp = tl["E_clamp"].max() / abs(tl["E_total"][0])
    print(f"energy created by the clamp at u = 0: {clamp:.2e} of E0 (limit 1e-6)")
    c.check(clamp < 1e-6, f"the u >= 0 clamp created {clamp:.2e} of the energy")
    print(f"density peak at r = {fig['r_peak']:.4f}, analytic R = {fig['R_shock']:.4f}: "
          f"ratio {ratio:.4f} (limit 1 +- {prm['r_tol']})")
    print(f"peak density {fig['rho_peak']:.3f}, ambient {fig['rho_ambient']:.4f}: "
          f"ratio {jump:.3f} (limit > {prm['jump']})")
    print(f"energy: max |E - E0| / E0 = {dE:.3e} (limit {prm['e_tol']}); "
          f"momentum |p| / sum m|v| = {dp:.2e}")
    # Spherical symmetry: the peak radius of each of the 8 octants agrees with the whole to the
    # lattice's anisotropy (measured: identical, the ICs are mirror-symmetric about the centre;
    # rounding in the tree order could break that by a bin); limit 2 bins.
    d = pos - 0.5
    for octant in range(8):
        sel = np.all((d > 0) == np.array([(octant >> k) & 1 for k in range(3)], bool), axis=1)
        fo = sedov.blast_figures(pos[sel], rho[sel], 1.0, t)
        bins = 3 if prm.get("glass") else 2  # a glass is not mirror-symmetric
        c.check(abs(fo["r_peak"] - fig["r_peak"]) <= 0.0125 * bins + 1e-12,
                f"octant {octant}: peak at {fo['r_peak']:.4f}, whole {fig['r_peak']:.4f}")
    c.check(abs(ratio - 1) < prm["r_tol"], f"peak radius ratio {ratio:.4f} off by more than "
            f"{prm['r_tol']}")
    c.check(jump > prm["jump"], f"peak / ambient density {jump:.3f} <= {prm['jump']}")
    c.check(dE < prm["e_tol"], f"energy error {dE:.3e} >= {prm['e_tol']}")
    c.check(dp < 1e-10, f"momentum {dp:.2e} of sum m|v|")


if __name__ == "__main__":
    c.main(body)
