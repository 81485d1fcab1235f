#!/usr/bin/env python3
"""Acceptance: an equilibrium Plummer sphere (N = 1024, G = 1, eps = 0.02) integrated with the fixed
step dt = 0.002 for 5000 steps (t = 0 .. 10, several crossing times) by `multizoom run`.

Usage: test_plummer_energy.py EXE DATA SCRATCH [direct|tree]. `direct` (the default, the acceptance
test) sets gravity.method: direct; `tree` runs the same problem with the tree solver.

Checks and tolerances:
- |E(t) - E(0)| / |E(0)| on every timeline row below a bound per method, a few times what is
  measured, so that a force error well below the obvious ones (sign, factor, missing pair, broken
  integrator: errors of order 1) still fails. Direct: < 1e-5 (measured 1.6e-6 .. 2.2e-6, the
  kick-drift-kick leapfrog's own error at this dt and softening). Tree (theta = 0.8, quadrupoles):
  < 1e-3 (measured 2.2e-4 .. 2.8e-4, the tree's force errors). The project's acceptance criterion,
  2e-3 for both, is 900x the direct summation's measured error: it would not catch a bug that
  leaves the energy to 1e-3.
- |p(t) - p(0)| below a bound times sum m|v|. Direct: < 1e-12 (measured 5e-16: the pair forces are
  antisymmetric, so momentum is conserved to round-off, where the tree's forces, which are not, give
  1.4e-4). Tree: < 2e-3 (its forces are not pairwise antisymmetric; measured 1.4e-4 .. 3.9e-4 with
  theta = 0.8).
- E_kin, E_pot and E_total at step 0 agree with an independent numpy computation (direct O(N^2) sum
  over pairs of -G m_i m_j / sqrt(r^2 + eps^2), plus sum m v^2 / 2) on snapshot_0000 (written at
  t = 0) and on the IC file. Direct: to 1e-10 relative; both sides differ only in summation order
  (measured 2e-15), so 1e-10 catches any real difference (softening form, self-interaction, factor
  1/2). Tree: E_kin to 1e-10, E_pot and E_total to 1e-3 (the tree potential is an expansion; theta =
  0.8 with quadrupoles, measured 1.4e-5).
- The run really evolved: the mean displacement from t = 0 to 10 exceeds 0.1 (measured ~1.5, the
  half-mass radius is ~0.8), and the virial ratio 2K/|W| stays within [0.85, 1.15] (an equilibrium
  sphere; measured 0.98..1.03), so energy conservation is not met by particles that do not move.
"""

import sys

import numpy as np

import common as c

METHOD = sys.argv[4] if len(sys.argv) > 4 else "direct"
E_POT_TOL = {"direct": 1e-10, "tree": 1e-3}[METHOD]
# Bounds on the energy error |E(t) - E(0)| / |E(0)| and the momentum drift / sum m|v|, a few times
# the measured values (direct: 2.2e-6 and 5e-16, round-off; tree: 2.8e-4 and 3.9e-4): the docstring.
E_TOL = {"direct": 1e-5, "tree": 1e-3}[METHOD]
P_TOL = {"direct": 1e-12, "tree": 2e-3}[METHOD]

N, SEED, G, EPS, DT, T_END = 1024, 7, 1.0, 0.02, 0.002, 10.0
STEPS = 5000


def body():
    exe, _, scratch = c.args()
    ics = c.make_plummer(exe, scratch, N, seed=SEED, G=G)
    cfg = c.write_config(f"{scratch}/run.yaml", {
        "ics": {"file": "ics.hdf5"},
        "units": {"G": G},
        "time": {"begin": 0.0, "end": T_END, "dt": DT},
        "output": {"dir": "out", "times": [0.0, T_END]},
        "gravity": {"softening": EPS, "method": METHOD},
        "checkpoint": {"every_steps": 1000},
        "threads": 2,
    })
    r = c.run_ok([exe, "run", cfg], timeout=1800)
    print(f"run ({METHOD} gravity): {r.wall:.1f} s wall")
    out = f"{scratch}/out"

    header, rows, t = c.read_timeline(f"{out}/timeline.csv")
    steps = t["step"].astype(int)
    c.check(steps[0] == 0 and t["time"][0] == 0.0, "first timeline row is not step 0 at t = 0")
    c.check(np.array_equal(steps, np.arange(STEPS + 1)),
            f"timeline steps are not 0..{STEPS} (rows {len(steps)}, last {steps[-1]})")
    c.check(abs(t["time"][-1] - T_END) < 1e-9, f"last timeline time {t['time'][-1]} != {T_END}")

    # Energy conservation.
    E = t["E_total"]
    c.check(np.all(np.isfinite(E)), "non-finite energy in timeline")
    dE = np.abs(E - E[0]) / abs(E[0])
    worst = int(np.argmax(dE))
    print(f"max |E(t)-E(0)|/|E(0)| = {dE[worst]:.3e} at step {steps[worst]}; "
          f"final {dE[-1]:.3e}")
    c.check(dE[worst] < E_TOL,
            f"energy error {dE[worst]:.3e} at step {steps[worst]} exceeds {E_TOL:g} ({METHOD})")
    c.check(np.allclose(t["E_total"], t["E_kin"] + t["E_pot"] + t["E_therm"], rtol=1e-12, atol=0),
            "E_total != E_kin + E_pot + E_therm")

    # Independent energy at t = 0: from snapshot_0000 and from the IC file.
    s0 = f"{out}/snapshot_0000.hdf5"
    c.check(c.header(s0)["Time"] == 0.0, "snapshot_0000 is not at t = 0")
    for label, path in (("snapshot_0000", s0), ("IC file", ics)):
        p = c.read_particles(path)
        x, v, m = p["Coordinates"], p["Velocities"], p["Masses"]
        c.check(len(m) == N, f"{label}: {len(m)} particles, expected {N}")
        e_kin = 0.5 * np.sum(m * np.einsum("ij,ij->i", v, v))
        e_pot = c.plummer_potential_energy(x, m, G, EPS)
        for name, ref, got, tol in (("E_kin", e_kin, t["E_kin"][0], 1e-10),
                                    ("E_pot", e_pot, t["E_pot"][0], E_POT_TOL),
                                    ("E_total", e_kin + e_pot, E[0], E_POT_TOL)):
            rel = abs(got - ref) / abs(ref)
            print(f"{label}: {name}(0) code {got:.17g} numpy {ref:.17g} rel diff {rel:.2e}")
            c.check(rel < tol, f"{label}: {name} at step 0 differs from numpy by {rel:.3e} "
                               f"(tolerance {tol:g})")

    # Momentum conservation, against the scale sum m|v| (numpy, at both snapshot times).
    a = c.read_particles(s0)
    b = c.read_particles(f"{out}/snapshot_0001.hdf5")
    c.check(np.array_equal(a["ParticleIDs"], b["ParticleIDs"]), "particle IDs changed during the run")
    scale = min(np.sum(s["Masses"] * np.linalg.norm(s["Velocities"], axis=1)) for s in (a, b))
    p = np.stack([t["p_x"], t["p_y"], t["p_z"]], axis=1)
    dp = np.linalg.norm(p - p[0], axis=1)
    print(f"max |p(t)-p(0)| = {dp.max():.3e} = {dp.max() / scale:.3e} * sum m|v| ({scale:.4g})")
    c.check(dp.max() < P_TOL * scale,
            f"momentum drift {dp.max():.3e} exceeds {P_TOL:g} * sum m|v| = {P_TOL * scale:.3e} "
            f"({METHOD})")

    # The system evolved, and stayed in virial equilibrium.
    disp = np.mean(np.linalg.norm(b["Coordinates"] - a["Coordinates"], axis=1))
    q = 2 * t["E_kin"] / np.abs(t["E_pot"])
    print(f"mean displacement t=0..10: {disp:.3f}; virial ratio 2K/|W| in [{q.min():.3f}, "
          f"{q.max():.3f}]")
    c.check(disp > 0.1, f"particles hardly moved (mean displacement {disp:.3g})")
    c.check(q.min() > 0.85 and q.max() < 1.15,
            f"virial ratio left [0.85, 1.15]: [{q.min():.3f}, {q.max():.3f}]")
    c.check(c.header(f"{out}/snapshot_0001.hdf5")["Time"] == T_END, "final snapshot not at t = 10")


if __name__ == "__main__":
    c.main(body)
