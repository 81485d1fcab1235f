#!/usr/bin/env python3
"""A zoom of a static medium (issue 6): uniform adiabatic gas at rest (u = 0.03, rho = 1, unit
periodic box, G = 1) on a 12^3 lattice (the parent, recording the region of side 0.5 around
(0.6, 0.6, 0.5)) and on a 24^3 lattice (the child's ICs), replayed with refine 8 to t = 0.6 (about
one sound crossing of the region, c_s = 0.18). Nothing moves in the exact solution: the mass inside
the region stays at 1/8 and no mass crosses it.

Checks:
1. default replay (outflow_margin 0.25: gas leaving is removed only 0.25 H outside): the mass
   removed is under 1% of the region's (measured 0.06%), while removing gas at the face
   (outflow_margin 0, the paper) removes more than 3% (measured 6.1%): there a particle removed at
   the face leaves a hole that nothing refills, and the boundary is a sink;
2. the mass inside the region drifts by less than 7% in both (measured 4.9% default, 6.1% paper):
   a known residual, not agreement. The interface between the child's lattice and the parent's
   split particles starts 15% denser than the bulk (two independent sets place close pairs there)
   and relaxes by pushing the face layer outward, into the margin (docs/multizoom.md, limits).
   The bound catches a boundary that leaks more than today's.
"""

import csv
import os

import h5py
import numpy as np

import common as c

CENTER = [0.6, 0.6, 0.5]
LO = np.array(CENTER) - 0.25


def mass_inside(path):
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        x, m = g["Coordinates"][:], g["Masses"][:]
    return float(m[np.all((x >= LO) & (x < LO + 0.5), axis=1)].sum())


def main():
    exe, _, scratch = c.args()
    for n in (12, 24):
        c.run_ok([exe, "ic", "pancake",
                  c.write_config(os.path.join(scratch, f"ic{n}.yaml"),
                                 {"pancake": {"case": "tilted", "lattice": n, "amplitude": 0.0},
                                  "output": {"file": f"ics{n}.hdf5"}})], quiet=True)
    env = {"OMP_NUM_THREADS": "2", "OMP_WAIT_POLICY": "passive"}

    def run(name, extra):
        cfg = {"box": {"periodic": True}, "hydro": {"enabled": True, "neighbours": 25},
               "output": {"dir": name, "times": [0.0, 0.6]}}
        cfg.update(extra)
        c.run_ok([exe, "run", c.write_config(os.path.join(scratch, name + ".yaml"), cfg)],
                 env=env, quiet=True)
        return os.path.join(scratch, name)

    parent = run("parent", {"ics": {"file": "ics12.hdf5"}, "gravity": {"softening": 0.02},
                            "time": {"begin": 0.0, "end": 0.6, "dt": 0.01},
                            "record": {"center": CENTER, "size": 0.5}})
    results = {}
    for name, margin in (("child", None), ("child_paper", 0.0)):
        replay = {"dir": os.path.join(parent, "boundary"), "refine": 8}
        if margin is not None:
            replay["outflow_margin"] = margin
        d = run(name, {"ics": {"file": "ics24.hdf5"}, "gravity": {"softening": 0.01},
                       "time": {"begin": 0.0, "end": 0.6, "dt": 0.005}, "replay": replay})
        m0 = mass_inside(os.path.join(d, "snapshot_0000.hdf5"))
        m1 = mass_inside(os.path.join(d, "snapshot_0001.hdf5"))
        with open(os.path.join(d, "zoom.csv"), newline="") as f:
            last = list(csv.DictReader(f))[-1]
        results[name] = (m0, m1, float(last["out_mass_total"]), float(last["in_mass_total"]))
        print(f"{name}: mass inside {m0:.5f} -> {m1:.5f} ({(m1 - m0) / m0:+.2%}), "
              f"outflow {results[name][2]:.5f}, inflow {results[name][3]:.5f}")
    m0, m1, out, _ = results["child"]
    p0, p1, pout, _ = results["child_paper"]
    c.check(abs(m0 - 0.125) < 1e-3, f"initial mass inside {m0}, expected 1/8")
    c.check(out < 0.01 * m0, f"default replay: {out} removed from a static medium")
    c.check(pout > 0.03 * p0, f"removal at the face: only {pout} removed (expected a sink)")
    c.check(abs(m1 - m0) < 0.07 * m0, f"default replay: mass inside drifted by {m1 - m0}")
    c.check(abs(p1 - p0) < 0.07 * p0, f"removal at the face: mass inside drifted by {p1 - p0}")

if __name__ == "__main__":
    c.main(main)
