#!/usr/bin/env python3
"""Checkpoint/restart is bit for bit (contract: "A run stopped and restarted ends bit for bit where an
unbroken run with the same thread count ends").

A Plummer sphere (N = 256, dt = 0.004, snapshots at t = 0.5 and 1.0, default gravity solver) is run unbroken to t = 1.0. Then,
each in its own output folder, runs that stop at t = 0.5 (time.end = 0.5) are continued to t = 1.0:
  A. with the configuration file and `--restart OUTDIR --set time.end=1.0`;
  B. with only `--restart OUTDIR/checkpoints/checkpoint_*.hdf5 --set time.end=1.0` (the configuration
     stored in the checkpoint is used);
  C. with the configuration file and `--restart OUTDIR/checkpoints/` after a run that checkpointed every
     50 steps, continuing from the newest one (the end-of-run checkpoint at step 125);
  D. from the intermediate checkpoint at step 100 of such a run (an explicit file, not the newest).
The same --threads 2 everywhere.

Tolerance: none. Coordinates, Velocities, Masses and ParticleIDs of the final snapshot must be identical
(numpy array_equal, in file order), and so must the snapshot at t = 0.5, the Header Time, and every
timeline.csv field except wall_s, for all rows (those after the restart are recomputed; those up to it
are carried over). The run is chaotic, so any difference in the restored state (a velocity half-kick,
a lost acceleration, a different time grid) grows and shows up, and N = 256 keeps it cheap (well under 1 s a run on free cores).
"""

import glob
import os

import numpy as np

import common as c

THREADS = "2"
DT = 0.004
HALF = 125  # step at t = 0.5
EVERY = 50  # checkpoint interval of legs C and D
FIELDS = ("Coordinates", "Velocities", "Masses", "ParticleIDs")


def snapshot_arrays(path):
    import h5py
    with h5py.File(path, "r") as f:
        return {k: f["PartType1"][k][...] for k in FIELDS}, f["Header"].attrs["Time"]


def compare_snapshots(ref, got, label):
    a, ta = snapshot_arrays(ref)
    b, tb = snapshot_arrays(got)
    c.check(ta == tb, f"{label}: Header Time {tb!r} != unbroken {ta!r}")
    for k in FIELDS:
        c.check(a[k].shape == b[k].shape and a[k].dtype == b[k].dtype,
                f"{label}: {k} shape/dtype {b[k].shape}/{b[k].dtype} != {a[k].shape}/{a[k].dtype}")
        if not np.array_equal(a[k], b[k]):
            diff = np.max(np.abs(a[k].astype(float) - b[k].astype(float)))
            raise c.TestFailure(f"{label}: {k} differs from the unbroken run (max |diff| {diff:.3e})")


def compare_timelines(ref, got, label, restart_step):
    h1, r1, _ = c.read_timeline(ref)
    h2, r2, _ = c.read_timeline(got)
    c.check(h1 == h2, f"{label}: timeline header differs")
    c.check(len(r1) == len(r2), f"{label}: timeline has {len(r2)} rows, unbroken {len(r1)}")
    keep = [i for i, h in enumerate(h1) if h != "wall_s"]
    after = 0
    for a, b in zip(r1, r2):
        if [a[i] for i in keep] != [b[i] for i in keep]:
            raise c.TestFailure(f"{label}: timeline row for step {a[0]} differs:\n  unbroken {a}\n"
                                f"  restarted {b}")
        after += int(a[0]) > restart_step
    c.check(after > 0, f"{label}: no timeline rows after the restart step {restart_step}")
    return after


def body():
    exe, _, scratch = c.args()
    c.make_plummer(exe, scratch, 256, seed=11)
    base = {
        "ics": {"file": "ics.hdf5"},
        "units": {"G": 1.0},
        "time": {"begin": 0.0, "end": 1.0, "dt": DT},
        "output": {"dir": "full", "times": [0.5, 1.0]},
        "gravity": {"softening": 0.05},
        "checkpoint": {"every_steps": 1000},
        "threads": 1,  # --threads 2 below overrides it
    }

    def cfg(name, end, out, every=1000):
        d = {k: dict(v) if isinstance(v, dict) else v for k, v in base.items()}
        d["time"]["end"] = end
        d["output"]["dir"] = out
        d["checkpoint"]["every_steps"] = every
        return c.write_config(f"{scratch}/{name}.yaml", d)

    c.run_ok([exe, "run", cfg("full", 1.0, "full"), "--threads", THREADS])
    full = f"{scratch}/full"
    ref_final, ref_half = f"{full}/snapshot_0001.hdf5", f"{full}/snapshot_0000.hdf5"
    c.check(os.path.isfile(ref_final) and os.path.isfile(ref_half), "unbroken run wrote no snapshots")

    def leg1(name, every=1000):
        conf = cfg(name, 0.5, name, every)
        c.run_ok([exe, "run", conf, "--threads", THREADS])
        out = f"{scratch}/{name}"
        c.check(os.path.isfile(f"{out}/snapshot_0000.hdf5"), f"{name}: no snapshot at t = 0.5")
        c.check(not os.path.exists(f"{out}/snapshot_0001.hdf5"),
                f"{name}: a snapshot for t = 1.0 exists although time.end = 0.5")
        _, _, t = c.read_timeline(f"{out}/timeline.csv")
        c.check(t["time"][-1] == 0.5 and int(t["step"][-1]) == HALF,
                f"{name}: first leg ended at step {t['step'][-1]} t = {t['time'][-1]}")
        return conf, out

    def verify(label, out, restart_step, r):
        c.check("restarted" in r.err, f"{label}: stderr does not say the run was restarted")
        c.check("warning" not in r.err, f"{label}: unexpected warning:\n{r.err}")
        compare_snapshots(ref_half, f"{out}/snapshot_0000.hdf5", label + " (t = 0.5)")
        compare_snapshots(ref_final, f"{out}/snapshot_0001.hdf5", label + " (t = 1.0)")
        n = compare_timelines(f"{full}/timeline.csv", f"{out}/timeline.csv", label, restart_step)
        c.check(not glob.glob(f"{out}/*.tmp") and not glob.glob(f"{out}/checkpoints/*.tmp"),
                f"{label}: temporary files left behind")
        print(f"{label}: identical to the unbroken run ({n} timeline rows after step {restart_step})")

    # A: configuration file + --restart OUTDIR.
    conf, out = leg1("a")
    r = c.run_ok([exe, "run", conf, "--restart", out, "--set", "time.end=1.0", "--threads", THREADS])
    verify("A (config + --restart OUTDIR)", out, HALF, r)

    # B: only --restart with the checkpoint file.
    _, out = leg1("b")
    ckpts = sorted(glob.glob(f"{out}/checkpoints/checkpoint_*.hdf5"))
    c.check(len(ckpts) == 1, f"B: expected one (end-of-run) checkpoint, found {ckpts}")
    r = c.run_ok([exe, "run", "--restart", ckpts[-1], "--set", "time.end=1.0",
                  "--threads", THREADS], cwd=scratch)
    verify("B (--restart CHECKPOINT only)", out, HALF, r)

    # C: checkpoints every EVERY steps; --restart the checkpoints/ folder (newest: the end, HALF).
    conf, out = leg1("c", every=EVERY)
    ckpts = sorted(os.path.basename(p) for p in glob.glob(f"{out}/checkpoints/checkpoint_*.hdf5"))
    c.check(ckpts == [f"checkpoint_{2 * EVERY:010d}.hdf5", f"checkpoint_{HALF:010d}.hdf5"],
            f"C: checkpoints kept (keep = 2): {ckpts}")
    r = c.run_ok([exe, "run", conf, "--restart", f"{out}/checkpoints", "--set", "time.end=1.0",
                  "--threads", THREADS])
    verify("C (config + --restart OUTDIR/checkpoints)", out, HALF, r)

    # D: from the intermediate checkpoint at step 2 * EVERY of a fresh first leg.
    conf, out = leg1("d", every=EVERY)
    r = c.run_ok([exe, "run", conf, "--restart", f"{out}/checkpoints/checkpoint_{2 * EVERY:010d}.hdf5",
                  "--set", "time.end=1.0", "--threads", THREADS])
    verify(f"D (--restart intermediate checkpoint, step {2 * EVERY})", out, 2 * EVERY, r)


if __name__ == "__main__":
    c.main(body)
