#!/usr/bin/env python3
"""Files written by GADGET-4 itself (tests/data/gadget4-box: 32^3 dark-matter particles, header arrays
of length 2, no Masses dataset but a MassTable, float32 Coordinates/Velocities, uint32 ParticleIDs)
are read correctly.

Checks and tolerances:
- `multizoom info` on the z = 0 snapshot and on the z = 45 ICs exits 0 and reports 32768 particles, all
  of type 1, and the 20 Mpc/h box.
- `multizoom accel --direct` (softening 0.025, G = 43.0071, box.periodic false) on the ICs writes
  /PartType1 with ParticleIDs (uint64) equal to the input IDs in input order, Acceleration (N x 3) and
  Potential (N), and for 200 random target particles these agree with an independent numpy direct sum
  (every other particle j, mass from MassTable, positions from the float32 file values) of
  a_i = G sum_j m (x_j - x_i) / (r^2 + eps^2)^(3/2) and phi_i = -G sum_j m / sqrt(r^2 + eps^2):
  |a_code - a_numpy| / |a_numpy| < 1e-10 and |phi_code - phi_numpy| / |phi_numpy| < 1e-10.
  Both are double-precision sums of the same 32767 terms in different orders (measured ~1e-13; the
  cancellation factor sum|terms| / |sum| is ~25 here), so 1e-10 leaves a wide margin for round-off
  and still catches any wrong mass, G, softening form, unit conversion or float32 misread (~1e-7).
"""

import re

import h5py
import numpy as np

import common as c

N = 32768
G, EPS = 43.0071, 0.025
N_TARGETS = 200


def body():
    exe, data, scratch = c.args()
    ics = f"{data}/gadget4-box/ics_N32_L20_z45.hdf5"
    snap = f"{data}/gadget4-box/snap_N32_L20_z0.hdf5"

    for path in (snap, ics):
        r = c.run_ok([exe, "info", path])
        c.check(re.search(rf"\b{N} particles\b", r.out), f"info {path}: no '{N} particles':\n{r.out}")
        c.check(re.search(rf"types 0\.\.5: 0 {N} 0 0 0 0", r.out),
                f"info {path}: type counts not reported as 0 {N} 0 0 0 0:\n{r.out}")
        c.check(re.search(r"box: \[20, 20, 20\]", r.out), f"info {path}: box not [20, 20, 20]:\n{r.out}")

    cfg = c.write_config(f"{scratch}/accel.yaml", {
        "units": {"G": G},
        "gravity": {"softening": EPS},
        "box": {"periodic": False},
        "threads": 2,
    })
    out = f"{scratch}/accel.hdf5"
    r = c.run_ok([exe, "accel", cfg, "--snapshot", ics, "--output", out, "--direct"], timeout=900)
    print(f"accel --direct on {N} particles: {r.wall:.1f} s wall; {r.err.strip()}")

    with h5py.File(ics, "r") as f:
        x = f["PartType1/Coordinates"][...].astype(np.float64)
        ids_in = f["PartType1/ParticleIDs"][...]
        m = float(f["Header"].attrs["MassTable"][1])
    with h5py.File(out, "r") as f:
        c.check("PartType1" in f, f"{out}: no /PartType1")
        c.check([k for k in f if k.startswith("PartType")] == ["PartType1"],
                f"{out}: unexpected particle groups {list(f)}")
        g = f["PartType1"]
        for name, shape in (("ParticleIDs", (N,)), ("Acceleration", (N, 3)), ("Potential", (N,))):
            c.check(name in g, f"{out}: /PartType1/{name} missing")
            c.check(g[name].shape == shape, f"{out}: {name} shape {g[name].shape}, expected {shape}")
        ids_out = g["ParticleIDs"][...]
        acc = g["Acceleration"][...]
        pot = g["Potential"][...]
    c.check(ids_out.dtype == np.uint64, f"ParticleIDs written as {ids_out.dtype}, expected uint64")
    c.check(np.array_equal(ids_out, ids_in.astype(np.uint64)),
            "output ParticleIDs differ from the input IDs (order or values)")
    c.check(np.all(np.isfinite(acc)) and np.all(np.isfinite(pot)), "non-finite accelerations")

    rng = np.random.default_rng(2024)
    targets = rng.choice(N, N_TARGETS, replace=False)
    worst_a = worst_p = 0.0
    for i in targets:
        d = x - x[i]
        r2 = np.einsum("ij,ij->i", d, d) + EPS * EPS
        r2[i] = np.inf  # no self-interaction
        rinv = 1.0 / np.sqrt(r2)
        a_ref = G * m * np.sum((rinv ** 3)[:, None] * d, axis=0)
        p_ref = -G * m * np.sum(rinv)
        ea = np.linalg.norm(acc[i] - a_ref) / np.linalg.norm(a_ref)
        ep = abs(pot[i] - p_ref) / abs(p_ref)
        worst_a, worst_p = max(worst_a, ea), max(worst_p, ep)
        c.check(ea < 1e-10, f"particle {i} (ID {ids_in[i]}): acceleration {acc[i]} vs numpy {a_ref} "
                            f"(rel {ea:.3e})")
        c.check(ep < 1e-10, f"particle {i} (ID {ids_in[i]}): potential {pot[i]} vs numpy {p_ref} "
                            f"(rel {ep:.3e})")
    print(f"{N_TARGETS} targets: max rel error acceleration {worst_a:.2e}, potential {worst_p:.2e}")


if __name__ == "__main__":
    c.main(body)
