#!/usr/bin/env python3
"""Comoving identity zoom (issue 14), the twin of test_identity_zoom.py in an expanding box.

Setup: `multizoom ic cosmo` Zel'dovich ICs (16^3 dark matter, 20 Mpc/h, flat LCDM, sigma_8 0.8)
at z = 45, gravity only, comoving integration to z = 4 (~130 steps of 10 Myr of cosmic time),
tree + Ewald, comoving Plummer softening 0.1 Mpc/h (8% of the spacing). The parent records the
region [5, 15)^3 Mpc/h; the children replay it with refine = 1 (their ICs: the parent's particles
inside). Velocities are momenta p = a^2 dx/dt here, so what the replay moves between records
(the near sources' positions) must move by p int dt / a^2, not by p dt (a^2 = 1/121 at z = 10).

Checks, on the particles inside at the start and at the end (the end point is at z = 4; the
region's matter has moved ~1 Mpc/h, clumps have formed):
1. a child with the parent's step: median position difference from the parent below 0.05
   softening lengths at z = 10 and below 0.2 at z = 4 (the bounds of the static-box twin: the
   replayed field's interpolation error, amplified by the growth of structure);
2. a child with a quarter of the parent's step (three force computations in four between two
   records: the tidal field interpolated in time, the near sources drifted from the last record)
   against a parent run at that step: it must follow it at least as closely as the child at the
   parent's step follows the parent, within 10%, at z = 10 (measured: 0.027 against 0.0275 eps).
   Near sources drifted by p dt instead of p int dt / a^2 (the bug this guards against) stay
   where they were recorded: 0.034 eps, 24% worse;
3. mass bookkeeping: inside at the end = initial + inserted - removed (zoom.csv).
"""

import csv
import os

import common as c

UNITS = {"length_in_cm": 3.0856775814913673e24 / 0.7, "mass_in_g": 1.98841e43 / 0.7,
         "velocity_in_cm_per_s": 1.0e5}
DT = 10.0e-3 / (3.0856775814913673e19 / 0.7 / 3.15576e16)  # 10 Myr in (Mpc/h) / (km/s)
EPS = 0.1


def positions(path):
    return c.positions_by_id(path, 1)


def median_difference(ref_dir, child_dir, snap):
    m, _, n = c.zoom_position_difference(ref_dir, child_dir, snap, 1)
    return m, n


def body():
    exe, _, scratch = c.args()
    c.run_ok([exe, "ic", "cosmo", c.write_config(os.path.join(scratch, "ic.yaml"), {
        "output": {"file": "ics.hdf5"},
        "cosmo_ics": {"n": 16, "box": 20.0, "gas": False, "seed": 5},
        "cosmology": {"z_begin": 45}})], quiet=True)
    env = {"OMP_NUM_THREADS": "2", "OMP_WAIT_POLICY": "passive"}

    def run(name, dt, extra):
        cfg = {"ics": {"file": "ics.hdf5"}, "box": {"periodic": True}, "units": UNITS,
               "cosmology": {"enabled": True, "z_begin": 45, "z_end": 4},
               "time": {"dt": dt}, "output": {"dir": name, "redshifts": [45, 10, 4]},
               "gravity": {"softening": EPS}, "hydro": {"enabled": False}}
        cfg.update(extra)
        c.run_ok([exe, "run", c.write_config(os.path.join(scratch, name + ".yaml"), cfg)],
                 cwd=scratch, env=env, quiet=True)
        return os.path.join(scratch, name)

    region = {"center": [10.0, 10.0, 10.0], "size": 10.0}
    parent = run("parent", DT, {"record": region})
    bdir = os.path.join(parent, "boundary")
    child = run("child", DT, {"replay": {"dir": bdir, "refine": 1}})
    quarter_parent = run("quarter_parent", DT / 4, {})
    quarter_child = run("quarter_child", DT / 4, {"replay": {"dir": bdir, "refine": 1}})

    m10, n = median_difference(parent, child, "snapshot_0001.hdf5")
    m4, _ = median_difference(parent, child, "snapshot_0002.hdf5")
    h10, _ = median_difference(quarter_parent, quarter_child, "snapshot_0001.hdf5")
    h4, _ = median_difference(quarter_parent, quarter_child, "snapshot_0002.hdf5")
    print(f"comoving identity zoom, {n} particles inside throughout, eps = {EPS} Mpc/h:")
    print(f"  child at the parent's step: median |dx| = {m10 / EPS:.3g} eps at z = 10, "
          f"{m4 / EPS:.3g} eps at z = 4")
    print(f"  child at a quarter of the parent's step against the parent at that step: "
          f"{h10 / EPS:.3g} eps at z = 10, {h4 / EPS:.3g} eps at z = 4")
    c.check(m10 < 0.05 * EPS and m4 < 0.2 * EPS, f"child: {m10 / EPS} / {m4 / EPS} eps")
    c.check(h10 < 0.05 * EPS and h4 < 0.2 * EPS, f"quarter-step child: {h10 / EPS} / {h4 / EPS} eps")
    c.check(h10 < 1.1 * m10, f"the quarter-step child ({h10 / EPS:.3g} eps) follows its parent "
            f"less closely than the child at the parent's step ({m10 / EPS:.3g} eps): are the near "
            f"sources drifted with int dt / a^2?")

    with open(os.path.join(child, "zoom.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    c0 = positions(os.path.join(child, "snapshot_0000.hdf5"))
    ce = positions(os.path.join(child, "snapshot_0002.hdf5"))
    inserted = sum(int(r["inserted"]) for r in rows)
    removed = sum(int(r["removed"]) for r in rows)
    c.check(len(ce) == len(c0) + inserted - removed,
            f"{len(ce)} particles at the end != {len(c0)} + {inserted} - {removed}")
    print(f"  bookkeeping: {len(c0)} + {inserted} inserted - {removed} removed = {len(ce)}")


if __name__ == "__main__":
    c.main(body)
