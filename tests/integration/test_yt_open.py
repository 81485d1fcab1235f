#!/usr/bin/env python3
"""Snapshots written by `multizoom run` open in yt (Debian's yt 4.1) as GADGET HDF5 datasets.

Two short runs of a Plummer sphere (N = 256, 5 steps): one in idealised units (G = 1, all unit
attributes 1, i.e. yt sees cgs), one in a physical unit system (kpc, 1e10 Msun, km/s, G derived), so
that a unit mix-up cannot hide behind factors of 1. For each final snapshot:
- yt.load picks a dataset class whose name contains 'Gadget' (GadgetHDF5Dataset);
- ds.particle_type_counts['PartType1'] == N and ('PartType1', 'particle_mass') has N entries;
- masses, positions and velocities converted to cgs by yt equal ours times UnitMass_in_g,
  UnitLength_in_cm and UnitVelocity_in_cm_per_s from our /Units group (matched by ParticleIDs via
  yt's particle_index), to 1e-12 relative (one multiplication by the unit each: round-off only), and
  ds.current_time equals Header Time * UnitLength_in_cm / UnitVelocity_in_cm_per_s in seconds;
- loaded without unit_base, yt's code-unit masses equal our Masses exactly.

yt 4.1's GadgetHDF5Dataset does not read the unit attributes from the file (it only does for
OWLS/EAGLE and Arepo files; plain GADGET units come from the user's unit_base, defaulting to kpc and
1e10 Msun), so the unit system is handed over as unit_base, read from the snapshot's own /Units group.
"""

import h5py
import numpy as np

import common as c

N = 256
PHYSICAL = {"length_in_cm": 3.085678e21, "mass_in_g": 1.989e43, "velocity_in_cm_per_s": 1e5}


def check_snapshot(path, label):
    import yt
    yt.set_log_level(40)
    with h5py.File(path, "r") as f:
        u = {k: float(f["Units"].attrs[k]) for k in
             ("UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s")}
        t_code = float(f["Header"].attrs["Time"])
    ours = c.read_particles(path)

    ds = yt.load(path, unit_base=dict(u))
    name = type(ds).__name__
    c.check("Gadget" in name, f"{label}: yt loaded {path} as {name}, not a Gadget dataset")
    counts = ds.particle_type_counts
    c.check(counts.get("PartType1") == N, f"{label}: yt particle_type_counts {counts}")
    ad = ds.all_data()
    mass = ad[("PartType1", "particle_mass")]
    c.check(len(mass) == N, f"{label}: yt found {len(mass)} PartType1 masses, expected {N}")
    ids = ad[("PartType1", "particle_index")].d.astype(np.uint64)
    order = np.argsort(ids)
    c.check(np.array_equal(ids[order], ours["ParticleIDs"]), f"{label}: yt particle IDs differ")
    m_g = mass.to("g").d[order]
    pos_cm = ad[("PartType1", "particle_position")].to("cm").d[order]
    vel_cms = ad[("PartType1", "particle_velocity")].to("cm/s").d[order]
    for what, got, ref in (("mass [g]", m_g, ours["Masses"] * u["UnitMass_in_g"]),
                           ("position [cm]", pos_cm, ours["Coordinates"] * u["UnitLength_in_cm"]),
                           ("velocity [cm/s]", vel_cms,
                            ours["Velocities"] * u["UnitVelocity_in_cm_per_s"])):
        rel = np.max(np.abs(got - ref)) / np.max(np.abs(ref))
        c.check(rel < 1e-12, f"{label}: yt {what} differs from ours (max rel {rel:.3e})")
    t_s = ds.current_time.to("s").d
    t_ref = t_code * u["UnitLength_in_cm"] / u["UnitVelocity_in_cm_per_s"]
    c.check(abs(t_s - t_ref) <= 1e-12 * abs(t_ref), f"{label}: yt time {t_s} s != {t_ref} s")

    ds_raw = yt.load(path)
    m_code = ds_raw.all_data()[("PartType1", "particle_mass")].in_units("code_mass").d
    ids_raw = ds_raw.all_data()[("PartType1", "particle_index")].d.astype(np.uint64)
    c.check(np.array_equal(m_code[np.argsort(ids_raw)], ours["Masses"]),
            f"{label}: yt code_mass values differ from our Masses")
    print(f"{label}: yt {yt.__version__} {name}: {N} particles; mass {m_g.sum():.6g} g, t = {t_s:.6g} s; "
          "masses, positions, velocities match")


def body():
    exe, _, scratch = c.args()
    c.make_plummer(exe, scratch, N, seed=5)
    c.make_plummer(exe, scratch, N, seed=5, G=43007.1, name="ics_phys.hdf5")
    runs = (("idealised", "ics.hdf5", {"G": 1.0}, 0.002, 0.01),
            ("physical (kpc, 1e10 Msun, km/s)", "ics_phys.hdf5", PHYSICAL, 1e-5, 5e-5))
    for i, (label, ics, units, dt, end) in enumerate(runs):
        cfg = c.write_config(f"{scratch}/run{i}.yaml", {
            "ics": {"file": ics},
            "units": units,
            "time": {"begin": 0.0, "end": end, "dt": dt},
            "output": {"dir": f"out{i}"},
            "gravity": {"softening": 0.02},
            "threads": 1,
        })
        c.run_ok([exe, "run", cfg])
        check_snapshot(f"{scratch}/out{i}/snapshot_0000.hdf5", label)


if __name__ == "__main__":
    c.main(body)
