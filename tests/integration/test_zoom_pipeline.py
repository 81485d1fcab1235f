#!/usr/bin/env python3
"""`multizoom zoom`: a two-level pipeline end to end, its generated configurations, the ICs it
splits from the parent, its summary, and resuming after a crash.

Problem: the tilted pancake (section 3 of the paper; gravity and SPH, G = 1, unit periodic box) on a
12^3 lattice, level 1 to t = 0.4 in 20 steps of 0.02 recording the region of side 0.5 centred at
(0.6, 0.6, 0.5), level 2 replaying it with `ics: from_parent`, refine 8 and the default halving of
the softening and the step (40 steps). About 10 s on two cores. Checks, and why they are exact or
what bounds them:
- the generated configurations (zoom_level.yaml): level 1 records exactly the pipeline's region;
  level 2 replays level 1's boundary folder with refine 8, softening 0.5 * 0.02, dt 0.5 * 0.02,
  and inherits the box and the times (all exact: the pipeline copies numbers);
- the from_parent ICs: every particle inside the region, masses exactly 1/8 of the parent's,
  unique IDs above the parent's largest, ParentIDs naming parent particles, u equal to the
  parent's (the pancake's u is uniform, so the gradient term is zero up to rounding: 1e-12); the
  mass inside the region within 3% of the parent's mass there (the faces cut parent cells whose
  randomly rotated children fall on either side: one layer of 12^3 cells is 8%/face at most, and
  the in/out errors cancel on average; measured 0.4%);
- the summary table: one row per level, level 2's start count equal to the IC file's, inflow and
  outflow equal to the last row of zoom.csv (to the printed 6 digits);
- a second run skips both levels ("done earlier") and prints the same numbers;
- resume: a second pipeline killed (SIGKILL) during level 2, after its first checkpoint, then
  rerun: level 1 is skipped, level 2 restarts from its checkpoint ("resumed") and ends bit for bit
  on the uninterrupted pipeline's final snapshot (same thread count: the restart contract).
"""

import os
import re
import signal
import subprocess
import time

import h5py
import numpy as np

import common as c

CENTER = [0.6, 0.6, 0.5]
SIZE = 0.5


def setup(exe, d):
    os.makedirs(d, exist_ok=True)
    c.write_config(f"{d}/ic.yaml", {"output": {"file": "ics.hdf5"},
                                    "pancake": {"case": "tilted", "lattice": 12}})
    c.run_ok([exe, "ic", "pancake", f"{d}/ic.yaml"])
    common = {"box": {"periodic": True}, "units": {"G": 1.0},
              "hydro": {"enabled": True}, "threads": 2}
    c.write_config(f"{d}/level1.yaml", {
        "ics": {"file": "ics.hdf5"}, **common,
        "time": {"begin": 0.0, "end": 0.4, "dt": 0.02},
        "output": {"dir": "level1", "times": [0.4]},
        "gravity": {"softening": 0.02}, "checkpoint": {"every_steps": 100}})
    c.write_config(f"{d}/level2.yaml", {
        **common, "output": {"dir": "level2", "times": [0.2, 0.4]},
        "checkpoint": {"every_steps": 4}})
    with open(f"{d}/pipe.yaml", "w") as f:
        f.write("levels:\n  - {config: level1.yaml}\n"
                f"  - {{config: level2.yaml, region: {{center: {CENTER}, size: {SIZE}}}, "
                "refine: 8, ics: from_parent}\n")
    return f"{d}/pipe.yaml"


def summary_rows(out):
    rows = [l.split() for l in out.splitlines() if re.match(r"\s*\d+\s", l)]
    c.check(len(rows) == 2, f"expected 2 summary rows, got:\n{out}")
    return rows


def body():
    exe, _, scratch = c.args()
    a = f"{scratch}/a"
    pipe = setup(exe, a)
    r = c.run_ok([exe, "zoom", pipe, "--threads", "2"], timeout=600)
    print(r.out)
    rows = summary_rows(r.out)

    # Generated configurations.
    l1 = open(f"{a}/level1/zoom_level.yaml").read()
    l2 = open(f"{a}/level2/zoom_level.yaml").read()
    c.check(re.search(r"record:\s*\n(\s+\S.*\n)*?\s+size: 0\.5", l1) is not None,
            f"level 1 does not record size 0.5:\n{l1}")
    m = re.search(r"center: \[([^\]]*)\]", l1)
    c.check(m is not None and [float(x) for x in m.group(1).split(",")] == CENTER,
            f"level 1 record centre:\n{l1}")
    c.check(f"dir: {a}/level1/boundary" in l2, f"level 2 replay dir:\n{l2}")
    for key, val in (("softening", 0.01), ("dt", 0.01), ("end", 0.4), ("refine", 8)):
        m = re.search(rf"\n\s+{key}: ([-0-9.e]+)", l2)
        c.check(m is not None and abs(float(m.group(1)) - val) < 1e-15,
                f"level 2 {key}: expected {val}, got {m and m.group(1)}")
    c.check(re.search(r"periodic: true", l2) is not None, "level 2 box not periodic")

    # The ICs split from the parent.
    with h5py.File(f"{a}/ics.hdf5") as f:
        ppos = f["PartType0/Coordinates"][:]
        pm = f["PartType0/Masses"][:]
        pid = f["PartType0/ParticleIDs"][:]
        pu = f["PartType0/InternalEnergy"][:]
    with h5py.File(f"{a}/level2/ics_from_parent.hdf5") as f:
        pos = f["PartType0/Coordinates"][:]
        m = f["PartType0/Masses"][:]
        ids = f["PartType0/ParticleIDs"][:]
        par = f["PartType0/ParentIDs"][:]
        u = f["PartType0/InternalEnergy"][:]
    lo = np.array(CENTER) - SIZE / 2
    inside = np.all((pos >= lo) & (pos < lo + SIZE), axis=1)
    c.check(inside.all(), f"{(~inside).sum()} split particles outside the region")
    c.check(np.allclose(m, pm[0] / 8, rtol=1e-15, atol=0), "child masses are not parent / 8")
    c.check(len(np.unique(ids)) == len(ids) and ids.min() > pid.max(), "child IDs not new/unique")
    c.check(np.isin(par, pid).all(), "ParentIDs that are no parent's ID")
    c.check(np.allclose(u, pu[0], rtol=1e-12), "child u differs from the uniform parent u")
    pin = np.all((ppos >= lo) & (ppos < lo + SIZE), axis=1)
    rel = m.sum() / pm[pin].sum() - 1
    print(f"split: {len(ids)} children of {len(np.unique(par))} parents; mass in region {rel:+.4f}")
    c.check(abs(rel) < 0.03, f"mass inside the region off by {rel:+.3%} (limit 3%)")

    # Summary against zoom.csv and the IC file.
    c.check(float(rows[1][1]) == len(ids), f"level 2 n_start {rows[1][1]} != {len(ids)}")
    last = open(f"{a}/level2/zoom.csv").read().strip().splitlines()[-1].split(",")
    for col, idx in ((3, 8), (4, 10)):
        c.check(abs(float(rows[1][col]) - float(last[idx])) <= 1e-5 * max(1e-12, float(last[idx])),
                f"summary column {col} {rows[1][col]} != zoom.csv {last[idx]}")
    c.check(float(last[8]) > 0, "no inflow into the level-2 region")
    c.check(rows[0][6] == "ran" and rows[1][6] == "ran", f"status: {rows}")

    # Rerun: nothing to do.
    r2 = c.run_ok([exe, "zoom", pipe, "--threads", "2"], timeout=120)
    rows2 = summary_rows(r2.out)
    c.check(all("done" in " ".join(x) for x in rows2), f"rerun did not skip:\n{r2.out}")
    c.check([x[:5] for x in rows2] == [x[:5] for x in rows], "rerun summary differs")

    # Crash during level 2, then resume.
    b = f"{scratch}/b"
    pipe_b = setup(exe, b)
    env = dict(os.environ)
    p = subprocess.Popen([exe, "zoom", pipe_b, "--threads", "2"], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, env=env)
    ck = f"{b}/level2/checkpoints"
    t0 = time.monotonic()
    while p.poll() is None and time.monotonic() - t0 < 300:
        if os.path.isdir(ck) and any(f.endswith(".hdf5") for f in os.listdir(ck)):
            break
        time.sleep(0.01)
    c.check(p.poll() is None, "the pipeline finished before it could be killed during level 2")
    p.send_signal(signal.SIGKILL)
    p.wait()
    c.check(not os.path.exists(f"{b}/level2/zoom_level_done"), "level 2 marked done after a kill")
    c.check(os.path.exists(f"{b}/level1/zoom_level_done"), "level 1 not marked done")
    r3 = c.run_ok([exe, "zoom", pipe_b, "--threads", "2"], timeout=600)
    print(r3.out)
    rows3 = summary_rows(r3.out)
    c.check("done" in " ".join(rows3[0]) and rows3[1][6] == "resumed", f"statuses:\n{r3.out}")
    for name in ("Coordinates", "Velocities", "InternalEnergy"):
        with h5py.File(f"{a}/level2/snapshot_0001.hdf5") as fa, \
                h5py.File(f"{b}/level2/snapshot_0001.hdf5") as fb:
            da, db = fa[f"PartType0/{name}"][:], fb[f"PartType0/{name}"][:]
        c.check(da.shape == db.shape and np.array_equal(da, db),
                f"resumed level 2 {name} differs from the uninterrupted run")
    c.check(rows3[1][1:5] == rows[1][1:5], f"resumed summary differs:\n{r3.out}\n{r.out}")
    print("pipeline: generated configs, split ICs, summary, skip and bit-for-bit resume ok")


if __name__ == "__main__":
    c.main(body)
