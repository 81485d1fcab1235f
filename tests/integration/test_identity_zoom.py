#!/usr/bin/env python3
"""Identity zoom (issue 6): gravity only, refine = 1, the child's ICs are the parent's particles
inside the region. Particles that stay inside must follow the parent's trajectories to within the
error of the replayed external field.

Setup: the perpendicular pancake displacement (dx = -0.025 sin(6 pi x)) on a 16^3 lattice, unit
periodic box, G = M = 1, collisionless (hydro off), Plummer softening eps = 0.05, tree + Ewald,
theta = 0.8. The parent runs 0 < t < 1.2 (the pancakes collapse at t ~ 0.8 and particles cross
them afterwards: more than one dynamical time 1 / sqrt(G rho) = 1) in steps of 0.02, recording the
region [0.25, 0.75)^3. Children replay it in the same periodic box.

Checks, on the particles present at t = 0 and at the end in the child (512 of 16^3 = 4096):
1. default replay (trilinear grid of one node per two mean spacings, linear time interpolation, near
   sources within 2 grid spacings computed directly): median position difference below 0.05 eps
   at t = 0.6 (measured 0.020 eps) and below 0.2 eps at t = 1.2, after shell crossing (measured
   0.093 eps). The bounds leave room for the difference of the parent's and the child's tree
   errors, which shell crossing amplifies;
2. the paper's replay (every outside particle on the grid, no near sources) is worse: the near
   sources reduce the median difference by more than 2 (measured 0.60 eps, 6x);
3. a recording every 4 child steps: linear time interpolation of the tidal field follows the
   child of a recording made at every child step at least twice as closely as holding the
   latest record (the paper's mode) does (measured 0.0037 vs 0.020 eps at t = 1.2);
4. mass bookkeeping: particles inside at the end = initial + inserted - removed (zoom.csv), and
   the inserted particles keep their parent IDs (refine = 1);
5. a recording parent and a replaying child stopped at t = 0.6 and restarted end bit for bit
   where the unbroken runs end (records, positions, IDs, zoom.csv).
"""

import csv
import os

import h5py
import numpy as np

import common as c

EPS = 0.05
LATTICE = 16


def positions(path):
    return c.positions_by_id(path, 0)


def median_difference(parent_dir, child_dir, snap):
    return c.zoom_position_difference(parent_dir, child_dir, snap, 0)


def main():
    exe, _, scratch = c.args()
    c.run_ok([exe, "ic", "pancake",
              c.write_config(os.path.join(scratch, "ic.yaml"),
                             {"pancake": {"case": "perpendicular", "lattice": LATTICE},
                              "output": {"file": "ics.hdf5"}})], quiet=True)
    common = {"ics": {"file": "ics.hdf5"}, "box": {"periodic": True},
              "gravity": {"softening": EPS}, "hydro": {"enabled": False}}

    def run(name, dt, extra):
        cfg = dict(common)
        cfg["time"] = {"begin": 0.0, "end": 1.2, "dt": dt}
        cfg["output"] = {"dir": name, "times": [0.0, 0.6, 1.2]}
        cfg.update(extra)
        r = c.run_ok([exe, "run", c.write_config(os.path.join(scratch, name + ".yaml"), cfg)],
                     env={"OMP_NUM_THREADS": "2", "OMP_WAIT_POLICY": "passive"}, quiet=True)
        return os.path.join(scratch, name), r

    parent, _ = run("parent", 0.02, {"record": {"center": [0.5, 0.5, 0.5], "size": 0.5}})
    bdir = os.path.join(parent, "boundary")
    c.check(len(os.listdir(bdir)) >= 1, "parent wrote no boundary file")
    child, r = run("child", 0.02, {"replay": {"dir": bdir, "refine": 1}})
    # The paper's mode needs a recording without near sources.
    parent0, _ = run("parent0", 0.02, {"record": {"center": [0.5, 0.5, 0.5], "size": 0.5,
                                                  "source_shell": 0.0}})
    paper, _ = run("paper", 0.02, {"replay": {"dir": os.path.join(parent0, "boundary"),
                                              "refine": 1}})
    # Time interpolation: the same children (step 0.015) replaying a coarse recording (parent step
    # 0.06, 4 child steps per record) and a fine one (parent step 0.015); a fine grid (17^3) in
    # both, so that the spatial interpolation error is small and the same. Linear interpolation
    # in time must follow the fine-recording child more closely than holding the latest record.
    grid17 = {"center": [0.5, 0.5, 0.5], "size": 0.5, "grid": 17}
    coarse, _ = run("coarse", 0.06, {"record": grid17})
    finerec, _ = run("finerec", 0.015, {"record": grid17})
    fine, _ = run("fine_child", 0.015,
                  {"replay": {"dir": os.path.join(finerec, "boundary"), "refine": 1}})
    cdir = os.path.join(coarse, "boundary")
    lin, _ = run("linear", 0.015, {"replay": {"dir": cdir, "refine": 1}})
    hold, _ = run("hold", 0.015, {"replay": {"dir": cdir, "refine": 1,
                                             "time_interpolation": "none"}})

    snap = "snapshot_0002.hdf5"
    m_child, p90_child, n = median_difference(parent, child, snap)
    m_mid, _, _ = median_difference(parent, child, "snapshot_0001.hdf5")
    m_paper, p90_paper, _ = median_difference(parent, paper, snap)
    m_lin, _, _ = median_difference(fine, lin, snap)
    m_hold, _, _ = median_difference(fine, hold, snap)
    print(f"identity zoom, {n} particles inside throughout, eps = {EPS}:")
    print(f"  default (near sources, CIC grid): median |dx| = {m_mid / EPS:.3g} eps at t = 0.6, "
          f"{m_child / EPS:.3g} eps at t = 1.2 (90th percentile {p90_child / EPS:.3g} eps)")
    print(f"  paper's (all outside matter on the grid): median {m_paper / EPS:.3g} eps at t = 1.2, "
          f"90th percentile {p90_paper / EPS:.3g} eps")
    print(f"  4 child steps per record, against the child of a record every step: linear time "
          f"interpolation {m_lin / EPS:.3g} eps, latest record (paper) {m_hold / EPS:.3g} eps")
    c.check(m_mid < 0.05 * EPS, f"median position difference at t = 0.6 {m_mid} >= 0.05 eps")
    c.check(m_child < 0.2 * EPS, f"median position difference at t = 1.2 {m_child} >= 0.2 eps")
    c.check(m_paper > 2 * m_child,
            f"near sources should reduce the error more than 2x: {m_paper} vs {m_child}")
    c.check(m_lin < 0.5 * m_hold,
            f"linear time interpolation ({m_lin}) not twice as close as none ({m_hold})")

    # Bookkeeping from zoom.csv.
    with open(os.path.join(child, "zoom.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    c0 = positions(os.path.join(child, "snapshot_0000.hdf5"))
    ce = positions(os.path.join(child, snap))
    inserted = sum(int(r["inserted"]) for r in rows)
    removed = sum(int(r["removed"]) for r in rows)
    c.check(len(ce) == len(c0) + inserted - removed,
            f"{len(ce)} particles at the end != {len(c0)} + {inserted} - {removed}")
    c.check(int(rows[-1]["particles"]) == len(ce), "zoom.csv particle count differs from snapshot")
    pend = positions(os.path.join(parent, snap))
    c.check(all(i in pend for i in ce), "refine = 1: every child particle keeps a parent ID")
    print(f"  bookkeeping: {len(c0)} + {inserted} inserted - {removed} removed = {len(ce)}")

    # Restarts: a recording parent and a replaying child stopped at t = 0.6 and restarted end
    # bit for bit where the unbroken runs end (boundary records, positions, IDs, zoom.csv).
    env = {"OMP_NUM_THREADS": "2", "OMP_WAIT_POLICY": "passive"}
    for name, ref, extra in [("parent_r", parent, {"record": {"center": [0.5, 0.5, 0.5],
                                                               "size": 0.5}}),
                             ("child_r", child, {"replay": {"dir": bdir, "refine": 1}})]:
        cfg = dict(common)
        cfg["time"] = {"begin": 0.0, "end": 0.6, "dt": 0.02}
        cfg["output"] = {"dir": name, "times": [0.0, 0.6, 1.2]}
        cfg.update(extra)
        c.run_ok([exe, "run", c.write_config(os.path.join(scratch, name + ".yaml"), cfg)],
                 env=env, quiet=True)
        out = os.path.join(scratch, name)
        c.run_ok([exe, "run", "--restart", out, "--set", "time.end=1.2"], env=env, quiet=True)
        a, b = positions(os.path.join(ref, snap)), positions(os.path.join(out, snap))
        c.check(sorted(a) == sorted(b) and all(np.array_equal(a[i], b[i]) for i in a),
                f"{name}: restarted run differs from the unbroken one")
        with open(os.path.join(ref, "zoom.csv")) as f1, open(os.path.join(out, "zoom.csv")) as f2:
            rows1 = [r.split(",")[:7] for r in f1.read().split()]
            rows2 = [r.split(",")[:7] for r in f2.read().split()]
        c.check(rows1 == rows2, f"{name}: zoom.csv differs after the restart")
    recs = {}
    for d in (parent, os.path.join(scratch, "parent_r")):
        r = {}
        for fn in sorted(os.listdir(os.path.join(d, "boundary"))):
            with h5py.File(os.path.join(d, "boundary", fn), "r") as f:
                off = f["Inflow/Offsets"][:]
                for k, st in enumerate(f["Steps/Step"][:]):
                    r[int(st)] = (f["Tidal/Acceleration"][k],
                                  f["Inflow/ParticleIDs"][off[k]:off[k + 1]])
        recs[d] = r
    a, b = recs.values()
    c.check(sorted(a) == sorted(b) and all(np.array_equal(a[s][0], b[s][0]) and
                                           np.array_equal(a[s][1], b[s][1]) for s in a),
            "the restarted recording differs from the unbroken one")
    print(f"  restarts at t = 0.6: parent recording ({len(a)} records) and child replay bit for bit")
    print("identity zoom: PASS")


if __name__ == "__main__":
    main()
