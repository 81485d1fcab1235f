#!/usr/bin/env python3
"""The command line and the run's outputs, as the contract describes them.

Checks (exact unless stated):
- `--version` exits 0 and prints "X.Y.Z (git REV)" with a hexadecimal revision of 7+ digits that,
  when the source tree is a git checkout, names an existing commit (a "-dirty" suffix is allowed).
- `--help` exits 0 and lists the subcommands (at least run, accel, ic, info); `SUB --help` exits 0 and
  prints the usage of SUB for every subcommand listed.
- A short Plummer run (N = 256, dt = 0.002, t = 0 .. 0.02, output.times [0.0123, 0.02] where 0.0123
  lies between grid points, output.timeline_every 4, checkpoints every 5 steps):
  - stderr has a progress line ("step N  time T") and the phase table with 'gravity' and 'peak memory';
  - timeline.csv has the contract's columns, a row for step 0 at t = 0, not a row for every step
    (timeline_every works, so the next check means something), and a row at every snapshot time
    (within TimeGrid's 1e-9 dt; the snapshot written between grid points is at that row exactly);
  - the snapshots' /Header Time equal the requested output times exactly (0.0123, 0.02);
  - used_parameters.yaml holds the defaults that were not given (gravity.opening_angle 0.8,
    gravity.quadrupole, checkpoint.keep, box.periodic), and used as a configuration itself reruns to
    bit-identical snapshots (so it records everything the run depended on);
  - `info` on a checkpoint exits 0 and shows its step and time; `info` on a snapshot reports N.
"""

import glob
import os
import re
import shutil
import subprocess

import numpy as np

import common as c

CONTRACT_COLUMNS = ["step", "time", "dt", "E_kin", "E_pot", "E_therm", "E_total", "p_x", "p_y",
                    "p_z", "wall_s"]
N, DT, T_END = 256, 0.002, 0.02
OUT_TIMES = [0.0123, 0.02]


def check_version(exe, repo):
    r = c.run_ok([exe, "--version"])
    text = (r.out + r.err).strip()
    m = re.search(r"\b(\d+\.\d+\.\d+)\b.*\bgit ([0-9a-f]{7,40})(-dirty)?\b", text)
    c.check(m, f"--version output has no 'X.Y.Z ... git REVISION': {text!r}")
    rev = m.group(2)
    if shutil.which("git") and os.path.isdir(os.path.join(repo, ".git")):
        p = subprocess.run(["git", "-C", repo, "cat-file", "-e", rev + "^{commit}"],
                           capture_output=True)
        c.check(p.returncode == 0, f"--version names revision {rev}, not a commit of {repo}")
    print(f"version: {text}")


def check_help(exe):
    r = c.run_ok([exe, "--help"])
    c.check("Usage" in r.out, f"--help prints no usage:\n{r.out}")
    subs = []
    section = re.search(r"(?ms)^Subcommands:\n(.*?)(?:\n\s*\n|\Z)", r.out)
    c.check(section, f"--help lists no subcommands:\n{r.out}")
    for line in section.group(1).splitlines():
        w = line.split()
        if w:
            subs.append(w[0])
    for need in ("run", "accel", "ic", "info"):
        c.check(need in subs, f"--help does not list subcommand '{need}' (lists {subs})")
    for s in subs:
        r = c.run_ok([exe, s, "--help"], quiet=True)
        c.check(re.search(rf"Usage: \S+ {s}\b", r.out), f"'{s} --help' prints no usage of {s}:\n{r.out}")
    print(f"--help lists {subs}; each SUB --help exits 0")


def body():
    exe, data, scratch = c.args()
    repo = os.path.dirname(os.path.dirname(data))
    check_version(exe, repo)
    check_help(exe)

    c.make_plummer(exe, scratch, N, seed=3)
    cfg = c.write_config(f"{scratch}/run.yaml", {
        "ics": {"file": "ics.hdf5"},
        "units": {"G": 1.0},
        "time": {"end": T_END, "dt": DT},  # time.begin from its default
        "output": {"dir": "out", "times": OUT_TIMES, "timeline_every": 4},
        "gravity": {"softening": 0.02},
        "checkpoint": {"every_steps": 5},
        "threads": 1,
    })
    r = c.run_ok([exe, "run", cfg])
    out = f"{scratch}/out"

    # stderr: progress and phase table.
    c.check(re.search(r"(?m)step\s+\d+\s+time\s+\S+", r.err), f"no progress line on stderr:\n{r.err}")
    c.check(re.search(r"(?m)^\s*gravity\s+\d", r.err), f"phase table lacks 'gravity':\n{r.err}")
    c.check("peak memory" in r.err, f"phase table lacks 'peak memory':\n{r.err}")
    c.check(not r.out.strip() or "Traceback" not in r.out, "unexpected stdout")

    # Snapshots at exactly the requested times.
    snaps = sorted(glob.glob(f"{out}/snapshot_*.hdf5"))
    names = [os.path.basename(s) for s in snaps]
    c.check(names == [f"snapshot_{i:04d}.hdf5" for i in range(len(OUT_TIMES))],
            f"snapshots written: {names}")
    times = [c.header(s)["Time"] for s in snaps]
    c.check(times == OUT_TIMES, f"snapshot Header Time {times!r} != requested {OUT_TIMES!r}")

    # timeline.csv
    header, rows, t = c.read_timeline(f"{out}/timeline.csv")
    missing = [col for col in CONTRACT_COLUMNS if col not in header]
    c.check(not missing, f"timeline.csv lacks columns {missing} (header {header})")
    c.check(t["step"][0] == 0 and t["time"][0] == 0.0, f"first row is not step 0 at t = 0: {rows[0]}")
    steps = t["step"].astype(int)
    total_steps = int(steps[-1])
    c.check(len(rows) < total_steps + 1, f"timeline_every 4 ignored: {len(rows)} rows for "
                                         f"{total_steps} steps")
    for ts in times:
        near = np.abs(t["time"] - ts)
        c.check(near.min() <= 1e-9 * DT, f"no timeline row at snapshot time {ts!r} "
                                         f"(closest {t['time'][np.argmin(near)]!r})")
    c.check(0.0123 in t["time"].tolist(), "the row at the off-grid output time 0.0123 is not exact")
    c.check(abs(t["time"][-1] - T_END) <= 1e-9 * DT, f"last row at t = {t['time'][-1]!r}")
    print(f"timeline: {len(rows)} rows for {total_steps} steps, times {t['time'].tolist()}")

    # used_parameters.yaml: defaults present; reusable as a configuration.
    used = f"{out}/used_parameters.yaml"
    c.check(os.path.isfile(used), "no used_parameters.yaml")
    text = open(used).read()
    for pattern, what in ((r"opening_angle:\s*0\.8\b", "gravity.opening_angle: 0.8"),
                          (r"quadrupole:\s*true", "gravity.quadrupole"),
                          (r"keep:\s*\d", "checkpoint.keep"),
                          (r"periodic:\s*false", "box.periodic"),
                          (r"begin:\s*0", "time.begin")):
        c.check(re.search(pattern, text), f"used_parameters.yaml lacks the default {what}:\n{text}")
    rerun = f"{scratch}/rerun"
    c.run_ok([exe, "run", used, "--set", f"output.dir={rerun}"])
    for s in snaps:
        a = c.read_particles(s)
        b = c.read_particles(f"{rerun}/{os.path.basename(s)}")
        for k in ("Coordinates", "Velocities", "Masses", "ParticleIDs"):
            c.check(np.array_equal(a[k], b[k]), f"rerun from used_parameters.yaml: {k} differs in "
                                                 f"{os.path.basename(s)}")
    print("used_parameters.yaml has the defaults and reruns to identical snapshots")

    # info on a checkpoint and a snapshot.
    ckpts = sorted(glob.glob(f"{out}/checkpoints/checkpoint_*.hdf5"))
    c.check(ckpts, "no checkpoints written")
    r = c.run_ok([exe, "info", ckpts[-1]])
    c.check(re.search(rf"Step\D+{total_steps}\b", r.out),
            f"info on {ckpts[-1]} does not show step {total_steps}:\n{r.out}")
    c.check(re.search(r"Time\D+0\.02\b", r.out), f"info on the checkpoint shows no time 0.02:\n{r.out}")
    r = c.run_ok([exe, "info", snaps[-1]])
    c.check(re.search(rf"\b{N} particles\b", r.out), f"info on a snapshot: no '{N} particles':\n{r.out}")


if __name__ == "__main__":
    c.main(body)
