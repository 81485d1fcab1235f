#!/usr/bin/env python3
"""Sod's shock tube (issue 4's acceptance problem) against the exact Riemann solution.

Runs examples/sod/ic.yaml and examples/sod/sod.yaml as they are (only the left lattice spacing,
the box's y and z sides, the step, the paths and the thread count are overridden): gamma = 5/3,
rho = 1, P = 1 | rho = 0.125, P = 0.1 on cubic lattices in a periodic box, interfaces at x = 0.5
and x = 0 (= 1), SPH without gravity (100 neighbours: examples/sod/README.md says why not 25),
fixed step, to t = 0.12. Arguments: SPACING LYZ DT BINS LIMIT_RHO LIMIT_V LIMIT_P.

Checks:
- the reference: waves from the interface at x = 0 stay outside 0.25 < x < 0.75 until t = 0.12
  (its rarefaction head reaches x = 0.155 and its shock x = 0.779), and the waves of the two
  interfaces meet only at t = 0.1355, so the exact solution of the periodic tube is the sum of two
  Riemann problems (multizoom_analysis.riemann.periodic_tube, itself tested against Toro's values
  by integration.riemann_reference);
- the L1 errors of BINS equal bins in 0.25 < x < 0.75 (mean |SPH bin mean - exact bin mean|, the
  exact solution averaged over the same particles) are below the limits.
  integration.sod (~42 s on two cores) is the acceptance test of issue 4: spacing 1/128, box 1 x 1/8 x 1/8 (18432
  particles), dt = 1e-3, 25 bins of width 0.02 (wider than the largest layer spacing in the
  window, 2.1 left spacings in the rarefied left star region, so no bin is empty; narrower than
  the smoothing lengths, so binning does not hide the smearing), limits 0.02 (density), 0.04
  (velocity), 0.02 (pressure); measured 0.0107, 0.0147, 0.0150.
  integration.sod_convergence (`converge` mode, ~20 s) runs the tube at spacings 1/64 and 1/128
  with the same Courant number (dt = 2e-3 and 1e-3) and bins of the same width in spacings (12 and
  25; at 1/64 a box 1 x 1/4 x 1/4, 9216 particles: at 1/8 the right lattice has 4 points across,
  too few for 100 neighbours within half the box) and requires each L1 error (density, velocity,
  pressure) to be smaller at 1/128 than at 1/64: convergence, with no limit calibrated on this
  code (issue 14; it replaces sod_coarse's limits, which were). Measured ratios 1.28, 1.30, 1.37:
  the errors fall only as spacing^0.4, because the largest part, the offset of the star states,
  is a zeroth-order lattice error;
- total energy E_total (timeline.csv) is conserved to 1e-4 relative: the pair terms conserve it
  exactly and the viscous heating returns the kinetic energy it removes; what remains is the KDK
  integration error, O(dt^2) (measured 1.5e-5 at 1/128); 1e-4 allows 7x that, while a missing or
  doubled heating term would break it by the whole kinetic energy (10% of E);
- total momentum stays zero to 1e-12 of the largest sum m |v| (antisymmetric pair forces: only
  rounding is left, measured 8e-15);
- every smoothing-length iteration converged (no warning on stderr).
"""

import os
import sys

import numpy as np

import common as c
from multizoom_analysis.profiles import read_gas
from multizoom_analysis.riemann import RiemannSolution
from multizoom_analysis.sod import SOD_LEFT, SOD_RIGHT, sod_errors

T_END = 0.12


def check_reference():
    """The waves of the second interface (x = 0 = 1) stay out of the window until T_END."""
    b = RiemannSolution(SOD_RIGHT, SOD_LEFT, 5.0 / 3.0).wave_speeds()
    reach_right, reach_left = b["right_head"] * T_END, 1.0 + b["left_head"] * T_END
    print(f"waves of x = 0 reach x < {reach_right:.4f} and x > {reach_left:.4f} at t = {T_END}")
    c.check(reach_right < 0.25 and reach_left > 0.75,
            "the window 0.25 < x < 0.75 sees the waves of the interface at x = 0")


def run_case(exe, data, scratch, spacing, lyz, dt, bins):
    """Runs the tube at one resolution; returns (L1 errors, energy drift, momentum drift)."""
    example = os.path.join(os.path.dirname(os.path.abspath(data)), "..", "examples", "sod")
    os.makedirs(scratch, exist_ok=True)
    ics = os.path.join(scratch, "ics.hdf5")
    out = os.path.join(scratch, "out")
    c.run_ok([exe, "ic", "sod", os.path.join(example, "ic.yaml"), "--set", f"output.file={ics}",
              "--set", f"sod.spacing={spacing!r}", "--set", f"sod.box=[1.0, {lyz!r}, {lyz!r}]"])
    r = c.run_ok([exe, "run", os.path.join(example, "sod.yaml"), "--set", f"ics.file={ics}",
                  "--set", f"output.dir={out}", "--set", f"time.dt={dt!r}", "--threads", "2"])
    print(f"run: {r.wall:.1f} s wall")
    c.check("warning" not in r.err, f"the run warned:\n{r.err[-2000:]}")

    snaps = sorted(f for f in os.listdir(out) if f.startswith("snapshot_"))
    gas = read_gas(os.path.join(out, snaps[-1]))
    c.check(abs(gas["time"] - T_END) < 1e-12, f"last snapshot at t = {gas['time']}, not {T_END}")
    res = sod_errors(gas, bins=bins)
    print(f"spacing {spacing}: {len(gas['Density'])} particles, {bins} bins in 0.25..0.75, "
          f"waves meet at t = {res['valid_until']:.4f}")
    for name in ("density", "velocity", "pressure", "internal_energy"):
        print(f"L1 {name:15s} {res['l1'][name]:.5f}")

    _, _, t = c.read_timeline(os.path.join(out, "timeline.csv"))
    E = t["E_total"]
    dE = np.max(np.abs(E - E[0])) / abs(E[0])
    print(f"energy: max |dE/E0| = {dE:.3e}; E_kin {t['E_kin'][-1]:.6f} of E {E[0]:.6f} at the end")
    pm = np.stack([t["p_x"], t["p_y"], t["p_z"]], axis=1)
    dp = np.max(np.linalg.norm(pm, axis=1)) / np.max(t["sum_m_abs_v"])
    print(f"momentum: max |p| / sum m|v| = {dp:.3e}")
    c.check(dE < 1e-4, f"total energy drifts by {dE:.3e} (limit 1e-4)")
    c.check(dp < 1e-12, f"momentum drifts by {dp:.3e} of sum m|v| (limit 1e-12)")
    return res["l1"]


def body():
    exe, data, scratch = c.args()
    check_reference()
    if sys.argv[4] == "converge":
        # converge SPACING LYZ DT BINS (coarse) SPACING LYZ DT BINS (fine): the L1 errors fall
        # with the spacing (same Courant number, bins of the same width in spacings).
        a = sys.argv[5:13]
        coarse = run_case(exe, data, os.path.join(scratch, "coarse"), float(a[0]), float(a[1]),
                          float(a[2]), int(a[3]))
        fine = run_case(exe, data, os.path.join(scratch, "fine"), float(a[4]), float(a[5]),
                        float(a[6]), int(a[7]))
        failed = []
        for name in ("density", "velocity", "pressure"):
            ratio = coarse[name] / fine[name]
            print(f"{name}: L1 {coarse[name]:.5f} at {a[0]} -> {fine[name]:.5f} at {a[4]}: "
                  f"ratio {ratio:.3f} (must exceed 1)")
            if not fine[name] < coarse[name]:
                failed.append(f"{name} {fine[name]:.5f} >= {coarse[name]:.5f}")
        c.check(not failed, "no convergence: " + "; ".join(failed))
        return
    spacing, lyz, dt, bins = float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6]), \
        int(sys.argv[7])
    limits = dict(zip(("density", "velocity", "pressure"), map(float, sys.argv[8:11])))
    l1 = run_case(exe, data, scratch, spacing, lyz, dt, bins)
    failed = [f"{name} {l1[name]:.5f} >= {limit}" for name, limit in limits.items()
              if not l1[name] < limit]
    for name, limit in limits.items():
        print(f"L1 {name:9s} {l1[name]:.5f} (limit {limit})")
    c.check(not failed, "L1 errors above the limits: " + "; ".join(failed))


if __name__ == "__main__":
    c.main(body)
