#!/usr/bin/env python3
"""The module seam (issue 15): two modules written on it, each in its own folder plus one line of
src/run/modules.def, against their analytic answers.

A. uniform_field: 64 dark-matter particles, self-gravity off, a uniform field g = (0.3, -0.2, 0.5),
   dt = 0.01 to t = 1. Under a constant acceleration the kick-drift-kick leapfrog is exact: each
   step adds h g to v and h v + h^2 g / 2 to x, so x(t) = x0 + v0 t + g t^2 / 2 and v(t) = v0 + g t
   up to round-off. Tolerance 1e-12 absolute (|x| <= 2, 100 steps of a few ulps of 2e-16 each: about
   1e-14; a missing half kick errs by h g / 2 = 2.5e-3). The energy budget: E_kin(t) - E_kin(0) =
   sum m g . (x - x0) = W_uniform_field exactly for this motion, so E_total - W_uniform_field is
   constant to 1e-12 (relative to E_kin(1) of order 0.1). A run stopped at t = 0.5 and restarted
   (the module's state in /Modules/uniform_field) ends bit for bit on the unbroken run; a restart
   that switches constant_heating on carries the earlier timeline rows over under the new header
   (its E_heating column empty there, filled after).
B. constant_heating: 27 gas particles, hydro and gravity off, du/dt = 2.5: u(t) = u0 + 2.5 t
   (tolerance 1e-12: 100 additions of 0.025 to u ~ 1 to 3), E_heating = sum m 2.5 t to 1e-12
   relative, and E_therm - E_heating constant to 1e-12 relative.
C. Bad input: uniform_field in a periodic box and a negative heating rate exit with status 2 naming
   the key.
"""

import os

import h5py
import numpy as np

import common as c

G_FIELD = np.array([0.3, -0.2, 0.5])
RATE = 2.5


def write_ics(path, ptype, pos, vel, mass, u=None):
    n = len(mass)
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        counts = np.zeros(6, dtype=np.uint64)
        counts[ptype] = n
        h.attrs["NumPart_ThisFile"] = counts
        h.attrs["NumPart_Total"] = counts
        h.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.uint64)
        h.attrs["MassTable"] = np.zeros(6)
        h.attrs["BoxSize"] = 0.0
        h.attrs["Time"] = 0.0
        h.attrs["Redshift"] = 0.0
        h.attrs["NumFilesPerSnapshot"] = np.int32(1)
        g = f.create_group(f"PartType{ptype}")
        g.create_dataset("Coordinates", data=pos)
        g.create_dataset("Velocities", data=vel)
        g.create_dataset("ParticleIDs", data=np.arange(1, n + 1, dtype=np.uint64))
        g.create_dataset("Masses", data=mass)
        if u is not None:
            g.create_dataset("InternalEnergy", data=u)
    return path


def by_id(path, ptype, names):
    with h5py.File(path, "r") as f:
        g = f[f"PartType{ptype}"]
        order = np.argsort(g["ParticleIDs"][...])
        return {k: g[k][...][order] for k in names}, f["Header"].attrs["Time"]


def base_config(ics, out, **sections):
    cfg = {"ics": {"file": ics}, "units": {"G": 1.0}, "gravity": {"enabled": False},
           "hydro": {"enabled": False}, "time": {"begin": 0.0, "end": 1.0, "dt": 0.01},
           "output": {"dir": out, "times": [0.5, 1.0]}, "checkpoint": {"every_steps": 0}}
    cfg.update(sections)
    return cfg


def uniform_field(exe, d):
    rng = np.random.default_rng(3)
    n = 64
    pos = rng.uniform(-1, 1, (n, 3))
    vel = rng.normal(0, 0.3, (n, 3))
    mass = rng.uniform(0.5, 1.5, n) / n
    ics = write_ics(f"{d}/ics.hdf5", 1, pos, vel, mass)
    field = {"enabled": True, "acceleration": G_FIELD.tolist()}
    cfg = c.write_config(f"{d}/run.yaml", base_config(ics, "out", uniform_field=field))
    c.run_ok([exe, "run", cfg, "--threads", "2"])
    for snap, t in (("snapshot_0000.hdf5", 0.5), ("snapshot_0001.hdf5", 1.0)):
        got, time = by_id(f"{d}/out/{snap}", 1, ("Coordinates", "Velocities"))
        c.check(abs(time - t) < 1e-12, f"{snap}: Time {time}, expected {t}")
        x = pos + vel * t + 0.5 * G_FIELD * t * t
        v = vel + G_FIELD * t
        ex = np.abs(got["Coordinates"] - x).max()
        ev = np.abs(got["Velocities"] - v).max()
        print(f"t = {t}: max |x - x_exact| = {ex:.2e}, max |v - v_exact| = {ev:.2e}")
        c.check(ex < 1e-12 and ev < 1e-12, f"{snap}: the motion in a uniform field is not exact")
    header, _, tl = c.read_timeline(f"{d}/out/timeline.csv")
    c.check("W_uniform_field" in header, f"timeline.csv lacks W_uniform_field: {header}")
    budget = tl["E_total"] - tl["W_uniform_field"]
    drift = np.abs(budget - budget[0]).max() / abs(tl["E_kin"][-1])
    print(f"E_total - W_uniform_field: largest change {drift:.2e} of E_kin(1)")
    c.check(drift < 1e-12, "E_total - W_uniform_field is not conserved")
    x1 = pos + vel + 0.5 * G_FIELD
    w = np.sum(mass[:, None] * G_FIELD * (x1 - pos))
    c.check(abs(tl["W_uniform_field"][-1] - w) < 1e-12 * abs(w),
            f"W_uniform_field {tl['W_uniform_field'][-1]}, expected {w}")
    # Restart from t = 0.5: the module's state comes back from the checkpoint.
    half = base_config(ics, "half", uniform_field=field)
    half["time"]["end"] = 0.5
    cfg2 = c.write_config(f"{d}/half.yaml", half)
    c.run_ok([exe, "run", cfg2, "--threads", "2"])
    c.run_ok([exe, "run", cfg2, "--threads", "2", "--restart", f"{d}/half", "--set",
              "time.end=1.0"])
    a, _ = by_id(f"{d}/out/snapshot_0001.hdf5", 1, ("Coordinates", "Velocities"))
    b, _ = by_id(f"{d}/half/snapshot_0001.hdf5", 1, ("Coordinates", "Velocities"))
    for k in a:
        c.check(np.array_equal(a[k], b[k]), f"restarted run differs in {k}")
    _, _, tl2 = c.read_timeline(f"{d}/half/timeline.csv")
    c.check(np.array_equal(tl2["W_uniform_field"], tl["W_uniform_field"]),
            "restarted W_uniform_field differs")
    with h5py.File(sorted(os.scandir(f"{d}/half/checkpoints"), key=lambda e: e.name)[-1].path) as f:
        c.check("Modules/uniform_field" in f, "checkpoint lacks /Modules/uniform_field")
    # A restart that switches a module on: timeline.csv gains its column, the rows kept from
    # before the restart keep their values under the new header and leave the new column empty.
    cfg3 = c.write_config(f"{d}/third.yaml", half | {"output": {"dir": "third", "times": [0.5, 1.0]}})
    c.run_ok([exe, "run", cfg3, "--threads", "2"])
    c.run_ok([exe, "run", cfg3, "--threads", "2", "--restart", f"{d}/third", "--set",
              "time.end=1.0", "--set", "constant_heating.enabled=true"])
    import csv
    with open(f"{d}/third/timeline.csv") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    c.check(head[-2:] == ["W_uniform_field", "E_heating"], f"header after the restart: {head}")
    kept = [r for r in rows[1:] if int(r[0]) <= 50]
    c.check(len(kept) == 51 and all(r[-1] == "" and r[-2] != "" for r in kept),
            "rows before the restart are not carried over under the new header")
    c.check(all(r[-1] != "" for r in rows[1:] if int(r[0]) > 50), "rows after lack E_heating")
    c.check(all(len(r) == len(head) for r in rows), "ragged timeline.csv")


def constant_heating(exe, d):
    rng = np.random.default_rng(5)
    n = 27
    pos = rng.uniform(0, 1, (n, 3))
    vel = np.zeros((n, 3))
    mass = rng.uniform(0.5, 1.5, n) / n
    u0 = rng.uniform(1.0, 2.0, n)
    ics = write_ics(f"{d}/ics.hdf5", 0, pos, vel, mass, u0)
    cfg = c.write_config(f"{d}/run.yaml", base_config(
        ics, "out", constant_heating={"enabled": True, "rate": RATE}))
    c.run_ok([exe, "run", cfg, "--threads", "2"])
    for snap, t in (("snapshot_0000.hdf5", 0.5), ("snapshot_0001.hdf5", 1.0)):
        got, _ = by_id(f"{d}/out/{snap}", 0, ("InternalEnergy",))
        err = np.abs(got["InternalEnergy"] - (u0 + RATE * t)).max()
        print(f"t = {t}: max |u - (u0 + rate t)| = {err:.2e}")
        c.check(err < 1e-12, f"{snap}: u is not u0 + rate t")
    header, _, tl = c.read_timeline(f"{d}/out/timeline.csv")
    c.check("E_heating" in header, f"timeline.csv lacks E_heating: {header}")
    expect = mass.sum() * RATE * tl["time"]
    c.check(np.abs(tl["E_heating"] - expect).max() < 1e-12 * expect.max(),
            "E_heating is not sum m rate t")
    budget = tl["E_therm"] - tl["E_heating"]
    c.check(np.abs(budget - budget[0]).max() < 1e-12 * tl["E_therm"].max(),
            "E_therm - E_heating is not constant")


def bad_input(exe, d):
    rng = np.random.default_rng(1)
    ics = write_ics(f"{d}/ics.hdf5", 1, rng.uniform(0.1, 0.9, (8, 3)), np.zeros((8, 3)),
                    np.full(8, 0.125))
    cfg = base_config(ics, "out", uniform_field={"enabled": True, "acceleration": 1.0})
    cfg["box"] = {"periodic": True, "size": 1.0}
    r = c.run([exe, "run", c.write_config(f"{d}/periodic.yaml", cfg)])
    c.check(r.rc == 2 and "uniform_field.enabled" in r.err, "periodic uniform field:\n" + r.describe())
    cfg = base_config(ics, "out", constant_heating={"enabled": True, "rate": -1.0})
    r = c.run([exe, "run", c.write_config(f"{d}/negative.yaml", cfg)])
    c.check(r.rc == 2 and "constant_heating.rate" in r.err, "negative rate:\n" + r.describe())


def body():
    exe, _, scratch = c.args()
    for name, case in (("uniform_field", uniform_field), ("constant_heating", constant_heating),
                       ("bad_input", bad_input)):
        d = os.path.join(scratch, name)
        os.makedirs(d)
        print(f"--- {name}")
        case(exe, d)


if __name__ == "__main__":
    c.main(body)
