#!/usr/bin/env python3
"""SPH in the run loop: an adiabatic periodic gas (no gravity) with random subsonic motions.

Setup: a 12^3 lattice of gas particles in the unit periodic box, rho = 1, u = 1 (gamma = 5/3, so
c = 1.05), random velocities of r.m.s. 0.1 per axis (Mach ~0.15), dt = 0.002 (Courant number
dt c / h ~ 0.02 for h = H/2 ~ 0.08), 100 steps. Checks:
- total energy E_kin + E_therm (timeline.csv) is conserved to 1e-5 relative: the pair terms
  conserve it exactly, the viscous heating returns the kinetic energy it removes, so what is left is
  the KDK integration error O(dt^2) (measured 1.01e-6); 1e-5 allows 10x that, while the kinetic
  energy the viscosity turns into heat is 1.2e-2 of E: heating off by 1% of it (1.2e-4) fails;
- total momentum stays at its initial value to 1e-10 of sum m|v| (antisymmetric pair forces);
- the motions decay (viscosity works: E_kin falls) and the thermal energy rises by what they lose;
- the last snapshot carries InternalEnergy, Density and SmoothingLength (all positive), the SPH
  volumes fill the box (sum m / rho = 1 to 1%: the motions compress and rarefy the gas by ~7%
  locally, but the kernel estimate keeps the total volume to the lattice's discretisation error,
  measured 0.1%), and records the SPH kernel convention in /Parameters;
- a run stopped at t = 0.1 and restarted to 0.2 ends bit for bit where the unbroken one does
  (the checkpoint carries the hydrodynamic accelerations, du/dt and smoothing lengths).
"""

import os

import h5py
import numpy as np

import common as c


def body():
    exe, data, scratch = c.args()
    n = 12
    g = (np.arange(n) + 0.5) / n
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    pos = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    N = len(pos)
    rng = np.random.default_rng(4)
    vel = 0.1 * rng.standard_normal((N, 3))
    vel -= vel.mean(axis=0)
    ics = os.path.join(scratch, "ics.hdf5")
    with h5py.File(ics, "w") as f:
        h = f.create_group("Header")
        h.attrs["NumPart_ThisFile"] = np.array([N, 0, 0, 0, 0, 0], dtype=np.uint64)
        h.attrs["NumPart_Total"] = np.array([N, 0, 0, 0, 0, 0], dtype=np.uint64)
        h.attrs["MassTable"] = np.zeros(6)
        h.attrs["BoxSize"] = 1.0
        h.attrs["Time"] = 0.0
        p = f.create_group("PartType0")
        p["Coordinates"] = pos
        p["Velocities"] = vel
        p["ParticleIDs"] = np.arange(1, N + 1, dtype=np.uint64)
        p["Masses"] = np.full(N, 1.0 / N)
        p["InternalEnergy"] = np.ones(N)
    cfg = os.path.join(scratch, "run.yaml")
    c.write_config(cfg, {
        "ics": {"file": ics},
        "box": {"periodic": True},
        "time": {"begin": 0.0, "end": 0.2, "dt": 0.002},
        "output": {"dir": os.path.join(scratch, "out"), "times": [0.2]},
        "gravity": {"enabled": False},
        "hydro": {"gamma": 5.0 / 3.0, "neighbours": 32},
        "threads": 2,
    })
    c.run_ok([exe, "run", cfg])
    _, _, t = c.read_timeline(os.path.join(scratch, "out", "timeline.csv"))
    E, K, U = t["E_total"], t["E_kin"], t["E_therm"]
    dE = np.max(np.abs(E - E[0])) / abs(E[0])
    print(f"energy: max |dE/E0| = {dE:.3e}; E_kin {K[0]:.5f} -> {K[-1]:.5f}, "
          f"E_therm {U[0]:.5f} -> {U[-1]:.5f}")
    c.check(dE < 1e-5, f"total energy drifts by {dE:.3e} (limit 1e-5)")
    c.check(K[-1] < 0.9 * K[0], f"the motions did not decay ({K[0]} -> {K[-1]})")
    c.check(U[-1] > U[0], "viscous heating did not raise the thermal energy")
    pm = np.stack([t["p_x"], t["p_y"], t["p_z"]], axis=1)
    scale = t["sum_m_abs_v"][0]
    dp = np.max(np.linalg.norm(pm - pm[0], axis=1)) / scale
    print(f"momentum: max |dp| / sum m|v| = {dp:.3e}")
    c.check(dp < 1e-10, f"momentum drifts by {dp:.3e} of sum m|v|")
    snap = os.path.join(scratch, "out", "snapshot_0000.hdf5")
    with h5py.File(snap) as f:
        g0 = f["PartType0"]
        rho = g0["Density"][:]
        hs = g0["SmoothingLength"][:]
        u = g0["InternalEnergy"][:]
        conv = f["Parameters"].attrs["SmoothingLengthConvention"]
        kern = f["Parameters"].attrs["SPHKernel"]
    print(f"snapshot: density {rho.min():.4f}..{rho.max():.4f}, H {hs.min():.4f}..{hs.max():.4f}")
    with h5py.File(snap) as f:
        m = f["PartType0/Masses"][:]
    vol = np.sum(m / rho)
    print(f"sum m / rho = {vol:.5f} (box volume 1)")
    c.check(abs(vol - 1) < 0.01, f"SPH volumes sum to {vol} (box volume 1)")
    c.check(np.all(hs > 0) and np.all(u > 0), "smoothing lengths or energies not positive")
    # Restart: stop at 0.1, continue to 0.2, compare with the unbroken run.
    half = os.path.join(scratch, "half")
    c.run_ok([exe, "run", cfg, "--set", f"output.dir={half}", "--set", "time.end=0.1"])
    c.run_ok([exe, "run", cfg, "--restart", half, "--set", f"output.dir={half}",
              "--set", "time.end=0.2"])
    with h5py.File(snap) as f, h5py.File(os.path.join(half, "snapshot_0000.hdf5")) as g:
        for k in ["Coordinates", "Velocities", "InternalEnergy", "Density", "SmoothingLength"]:
            c.check(np.array_equal(f["PartType0"][k][:], g["PartType0"][k][:]),
                    f"restarted run differs in {k}")
    as_text = lambda v: v.decode() if isinstance(v, bytes) else str(v)
    c.check("support radius" in as_text(conv), "kernel convention not recorded")
    c.check(as_text(kern) == "cubic_spline", f"kernel name {as_text(kern)!r}")


if __name__ == "__main__":
    c.main(body)
