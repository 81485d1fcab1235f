#!/usr/bin/env python3
"""Faults during a run lose nothing and bad numbers stop the run (issue 14).

1. Disk full. The output folder is a small tmpfs (when this runs as root and may mount one; else
   each file is capped with RLIMIT_FSIZE, which fails writes with EFBIG the same way). For a sweep
   of sizes the run must exit with status 1 (never a signal), name the cause (the system's error
   text) and the last good checkpoint, leave no *.tmp, and every file under a final name must be
   complete: each dataset equal, bit for bit, to the same file of an unbroken reference run. A
   restart from the last good checkpoint (copied to a disk with room) must then finish and write
   the reference's final snapshot bit for bit. The reference is this code's own run, but the
   comparison is of completeness, not of physics: any lost write shows as a difference.
2. Non-finite states stop the run: G = 1e308 (the kinetic energy overflows after a step), two
   coincident particles with zero softening (infinite accelerations), a velocity of 1e300 (the
   kinetic energy overflows), and an SPH run (the Evrard sphere) with a step 50 times too long must
   exit 1 naming the step (and, for a non-finite particle state, the particle ID and the field),
   and no snapshot or checkpoint may hold a non-finite value.
3. Energy drift: a Plummer sphere with a step 250 times too long must warn once (exit 0) that the
   energy drifted past diagnostics.energy_warning; the same run with the normal step must not.
4. Two runs into one folder: while a run holds the folder, a second run exits 2 naming the
   holder's PID; after the first is killed with SIGKILL the lock is gone and --restart works.
"""

import glob
import os
import resource
import shutil
import signal
import subprocess
import time

import h5py
import numpy as np

import common as c


def run_limited(cmd, cwd, fsize=None, timeout=300):
    """Runs cmd with an optional RLIMIT_FSIZE (bytes) and SIGXFSZ ignored; returns a Result."""
    def pre():
        if fsize is not None:
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    t0 = time.monotonic()
    p = subprocess.run([str(x) for x in cmd], cwd=cwd, capture_output=True, text=True,
                       timeout=timeout, preexec_fn=pre)
    return c.Result(cmd, p.returncode, p.stdout, p.stderr, time.monotonic() - t0)


def datasets(path):
    """{name: array} of every dataset of an HDF5 file."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, o[...]) if isinstance(o, h5py.Dataset)
                     else None)
    return out


def same_file(a, b):
    """None when the datasets of a and b are identical bit for bit, else a description."""
    da, db = datasets(a), datasets(b)
    if sorted(da) != sorted(db):
        return f"datasets differ: {sorted(set(da) ^ set(db))}"
    for k in da:
        if da[k].shape != db[k].shape or da[k].tobytes() != db[k].tobytes():
            return f"dataset {k} differs"
    return None


def all_finite(path):
    for k, v in datasets(path).items():
        if v.dtype.kind == "f" and not np.all(np.isfinite(v)):
            return k
    return None


def try_mount(point, kib):
    if os.geteuid() != 0:
        return False
    subprocess.run(["umount", point], capture_output=True)
    os.makedirs(point, exist_ok=True)
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={kib}k", "tmpfs", point],
                       capture_output=True)
    return r.returncode == 0


def disk_full(exe, scratch):
    ics = c.make_plummer(exe, f"{scratch}/ics", 1000, seed=11)
    cfg = {
        "ics": {"file": ics},
        "time": {"end": 0.2, "dt": 0.002},
        "output": {"dir": "out", "times": [0.0, 0.05, 0.1, 0.15, 0.2]},
        "gravity": {"method": "tree", "softening": 0.02},
        "checkpoint": {"every_steps": 10, "keep": 2},
        "threads": 1,
    }
    ref = f"{scratch}/ref"
    os.makedirs(ref)
    c.write_config(f"{ref}/run.yaml", cfg)
    c.run_ok([exe, "run", f"{ref}/run.yaml"], cwd=ref, quiet=True)
    mnt = f"{scratch}/mnt"
    use_tmpfs = try_mount(mnt, 64)
    if use_tmpfs:
        subprocess.run(["umount", mnt], capture_output=True)
    how = "a tmpfs of SIZE KiB as output.dir" if use_tmpfs else "RLIMIT_FSIZE of SIZE KiB"
    print(f"disk full: {how}")
    sizes = [150, 260, 400, 560, 700, 800, 900, 1000] if use_tmpfs else \
        [20, 60, 100, 140, 170, 200, 230]
    for kib in sizes:
        d = f"{scratch}/full_{kib}"
        os.makedirs(d)
        if use_tmpfs:
            c.check(try_mount(mnt, kib), f"mount of a {kib} KiB tmpfs failed")
            out = f"{mnt}/out"
            limit = None
        else:
            out = f"{d}/out"
            limit = kib * 1024
        run_cfg = dict(cfg, output=dict(cfg["output"], dir=out))
        c.write_config(f"{d}/run.yaml", run_cfg)
        try:
            r = run_limited([exe, "run", f"{d}/run.yaml"], cwd=d, fsize=limit)
            if r.rc == 0:
                print(f"  {kib} KiB: the run fitted")
                continue
            c.check(r.rc == 1, f"{kib} KiB: exit status {r.rc}, expected 1\n{r.describe()}")
            cause = "No space left on device" if use_tmpfs else "File too large"
            c.check(cause in r.err, f"{kib} KiB: stderr lacks the cause '{cause}'\n{r.err}")
            c.check("last good checkpoint" in r.err, f"{kib} KiB: no last good checkpoint named")
            c.check(not c.crash_markers(r.err), f"{kib} KiB: crash markers\n{r.err}")
            tmp = glob.glob(f"{out}/**/*.tmp", recursive=True)
            c.check(not tmp, f"{kib} KiB: temporary files left: {tmp}")
            committed = sorted(glob.glob(f"{out}/snapshot_*.hdf5") +
                               glob.glob(f"{out}/checkpoints/checkpoint_*.hdf5"))
            for f in committed:
                rel = os.path.relpath(f, out)
                refile = f"{ref}/out/{rel}"
                if not os.path.exists(refile):  # a checkpoint the reference pruned
                    continue
                diff = same_file(f, refile)
                c.check(diff is None, f"{kib} KiB: {rel} committed incomplete: {diff}")
            ckpts = sorted(glob.glob(f"{out}/checkpoints/checkpoint_*.hdf5"))
            print(f"  {kib} KiB: exit 1, {len(committed)} complete files, "
                  f"last checkpoint {os.path.basename(ckpts[-1]) if ckpts else 'none'}: "
                  f"{r.err.strip().splitlines()[-2][:90]}")
            if ckpts:
                # Restart on a disk with room from the last good checkpoint.
                moved = f"{d}/moved"
                shutil.copytree(out, moved)
                c.run_ok([exe, "run", f"{d}/run.yaml", "--set", f"output.dir={moved}",
                               "--restart", moved], cwd=d, quiet=True)
                diff = same_file(f"{moved}/snapshot_0004.hdf5", f"{ref}/out/snapshot_0004.hdf5")
                c.check(diff is None, f"{kib} KiB: the restarted run's last snapshot: {diff}")
        finally:
            if use_tmpfs:
                subprocess.run(["umount", mnt], capture_output=True)


def write_ics(path, pos, vel, mass):
    n = len(mass)
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        h.attrs["NumPart_ThisFile"] = np.array([0, n, 0, 0, 0, 0], dtype=np.uint64)
        h.attrs["NumPart_Total"] = np.array([0, n, 0, 0, 0, 0], dtype=np.uint64)
        h.attrs["MassTable"] = np.zeros(6)
        h.attrs["Time"] = 0.0
        g = f.create_group("PartType1")
        g["Coordinates"] = pos
        g["Velocities"] = vel
        g["ParticleIDs"] = np.arange(1, n + 1, dtype=np.uint64)
        g["Masses"] = mass


def expect_unstable(exe, d, name, argv, must):
    r = c.run([exe] + argv, cwd=d, quiet=True)
    c.check(r.rc == 1, f"{name}: exit status {r.rc}, expected 1\n{r.describe()}")
    for s in must:
        c.check(s in r.err, f"{name}: stderr lacks '{s}'\n{r.err}")
    c.check(not c.crash_markers(r.err), f"{name}: crash markers\n{r.err}")
    files = glob.glob(f"{d}/out/**/*.hdf5", recursive=True)
    for f in files:
        bad = all_finite(f)
        c.check(bad is None, f"{name}: {f} holds non-finite values in {bad}")
    print(f"  {name}: exit 1, {len(files)} finite files kept: {r.err.strip().splitlines()[-1][:110]}")


def non_finite(exe, scratch):
    print("non-finite states:")
    rng = np.random.default_rng(5)
    n = 64
    pos = rng.uniform(-1, 1, (n, 3))
    vel = np.zeros((n, 3))
    mass = np.full(n, 1.0 / n)
    base = {"ics": {"file": "ics.hdf5"}, "time": {"end": 0.05, "dt": 0.01},
            "output": {"dir": "out", "times": [0.0, 0.05]}, "threads": 1,
            "gravity": {"method": "direct", "softening": 0.05}, "checkpoint": {"every_steps": 1}}

    d = f"{scratch}/huge_G"
    os.makedirs(d)
    write_ics(f"{d}/ics.hdf5", pos, vel, mass)
    c.write_config(f"{d}/run.yaml", dict(base, units={"G": 1e308}))
    expect_unstable(exe, d, "G = 1e308", ["run", "run.yaml"], ["step", "not finite"])

    d = f"{scratch}/coincident"
    os.makedirs(d)
    p2 = pos.copy()
    p2[1] = p2[0]
    write_ics(f"{d}/ics.hdf5", p2, vel, mass)
    c.write_config(f"{d}/run.yaml", dict(base, gravity={"method": "direct", "softening": 0.0}))
    expect_unstable(exe, d, "coincident particles, zero softening", ["run", "run.yaml"],
                    ["particle ID 1", "acceleration"])

    d = f"{scratch}/fast"
    os.makedirs(d)
    v2 = vel.copy()
    v2[3] = [1e300, 0, 0]
    write_ics(f"{d}/ics.hdf5", pos, v2, mass)
    c.write_config(f"{d}/run.yaml", base)
    expect_unstable(exe, d, "a velocity of 1e300", ["run", "run.yaml"], ["step 0", "not finite"])

    # SPH: the Evrard sphere with a step 50 times the stable one blows up after some steps; the
    # checkpoints written before stay, finite.
    d = f"{scratch}/evrard"
    os.makedirs(d)
    c.write_config(f"{d}/ic.yaml", {"output": {"file": "ics.hdf5"}, "evrard": {"n": 2000}})
    c.run_ok([exe, "ic", "evrard", f"{d}/ic.yaml"], cwd=d, quiet=True)
    c.write_config(f"{d}/run.yaml", {
        "ics": {"file": "ics.hdf5"}, "time": {"end": 3.0, "dt": 0.05},
        "output": {"dir": "out", "times": [3.0]}, "threads": 1,
        "gravity": {"softening": 0.02}, "hydro": {"enabled": True, "neighbours": 40},
        "checkpoint": {"every_steps": 1, "keep": 2}, "diagnostics": {"energy_warning": 0}})
    # It ends either on a non-finite state or when particles thrown far away exceed the
    # single-precision tree's range (a clear error of its own): both name the step.
    expect_unstable(exe, d, "Evrard with a step 50 times too long", ["run", "run.yaml"],
                    ["step", "last good checkpoint"])


def energy_drift(exe, scratch):
    print("energy drift warning:")
    ics = c.make_plummer(exe, f"{scratch}/drift", 256, seed=3)
    for dt, want in ((0.5, True), (0.002, False)):
        d = f"{scratch}/drift_{dt}"
        os.makedirs(d)
        c.write_config(f"{d}/run.yaml", {
            "ics": {"file": ics}, "time": {"end": 10.0 if dt > 0.1 else 0.4, "dt": dt},
            "output": {"dir": "out"}, "threads": 1,
            "gravity": {"method": "direct", "softening": 0.02}})
        r = c.run_ok([exe, "run", f"{d}/run.yaml"], cwd=d, quiet=True)
        warned = r.err.count("energy has drifted")
        c.check(warned == (1 if want else 0),
                f"dt = {dt}: {warned} drift warnings, expected {1 if want else 0}\n{r.err}")
        _, rel, _ = c.conservation(f"{d}/out/timeline.csv")
        print(f"  dt = {dt}: max |dE/E| = {rel.max():.3g}, {warned} warning(s)")


def lock(exe, scratch):
    print("output folder lock:")
    d = f"{scratch}/lock"
    ics = c.make_plummer(exe, d, 2000, seed=9)
    c.write_config(f"{d}/run.yaml", {
        "ics": {"file": ics}, "time": {"end": 100.0, "dt": 0.01}, "output": {"dir": "out"},
        "gravity": {"method": "direct", "softening": 0.02}, "threads": 1,
        "checkpoint": {"every_steps": 5}})
    log = open(f"{d}/first.log", "w")  # a file: a pipe nobody reads would block the run
    first = subprocess.Popen([exe, "run", f"{d}/run.yaml"], cwd=d, stdout=subprocess.DEVNULL,
                             stderr=log)
    try:
        deadline = time.monotonic() + 60
        while not glob.glob(f"{d}/out/checkpoints/checkpoint_*.hdf5"):
            c.check(first.poll() is None,
                    f"the first run ended early: {open(f'{d}/first.log').read()}")
            c.check(time.monotonic() < deadline, "the first run wrote no checkpoint in 60 s")
            time.sleep(0.2)
        r = c.run([exe, "run", f"{d}/run.yaml"], cwd=d, quiet=True)
        c.check(r.rc == 2, f"second run: exit status {r.rc}, expected 2\n{r.describe()}")
        c.check(f"PID {first.pid}" in r.err, f"second run does not name PID {first.pid}:\n{r.err}")
        print(f"  second run refused: {r.err.strip()[:120]}")
        r = c.run([exe, "run", "--restart", f"{d}/out"], cwd=d, quiet=True)
        c.check(r.rc == 2 and f"PID {first.pid}" in r.err, f"restart while running: {r.describe()}")
    finally:
        first.send_signal(signal.SIGKILL)
        first.wait()
        log.close()
    r = c.run_ok([exe, "run", "--restart", f"{d}/out", "--set", "time.end=0.5"], cwd=d, quiet=True)
    print("  after SIGKILL of the holder, --restart runs (exit 0)")


def body():
    exe, _, scratch = c.args()
    disk_full(exe, scratch)
    non_finite(exe, scratch)
    energy_drift(exe, scratch)
    lock(exe, scratch)


if __name__ == "__main__":
    c.main(body)
