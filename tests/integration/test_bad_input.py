#!/usr/bin/env python3
"""Bad input is refused cleanly (contract: exit status 2; stderr names the file, the key or dataset,
and what is wrong; never a crash signal or core dump; never a corrupt or partial snapshot).

Every case runs in its own folder whose configuration writes into ./out, and must give:
- exit status exactly 2 (not 1, not a signal: a negative return code);
- stderr containing each of the case's expected substrings (the key, file or dataset name, and for a
  misspelt key the suggested correct one);
- no traceback / abort / sanitizer / raw HDF5 error-stack text on stderr;
- no snapshot_*.hdf5 (nor *.tmp) under the output folder.
A control case (a valid run) must exit 0 and write its snapshot, timeline and used_parameters.yaml,
so that the checks above are not passed by a program that refuses everything.
"""

import glob
import os
import shutil

import h5py
import numpy as np

import common as c

N = 64


def write_gadget_ics(path, pos, vel, ids, mass, box=0.0, omit=(), mass_table=None, n_header=None):
    """A GADGET-layout IC file: /Header attributes and /PartType1 datasets (minus those in omit)."""
    n = len(ids) if n_header is None else n_header
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        counts = np.array([0, n, 0, 0, 0, 0], dtype=np.uint64)
        h.attrs["NumPart_ThisFile"] = counts
        h.attrs["NumPart_Total"] = counts
        h.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.uint64)
        h.attrs["MassTable"] = np.zeros(6) if mass_table is None else np.asarray(mass_table, float)
        h.attrs["BoxSize"] = float(box)
        h.attrs["Time"] = 0.0
        h.attrs["Redshift"] = 0.0
        h.attrs["NumFilesPerSnapshot"] = np.int32(1)
        g = f.create_group("PartType1")
        for name, data in (("Coordinates", pos), ("Velocities", vel), ("ParticleIDs", ids),
                           ("Masses", mass)):
            if name not in omit:
                g.create_dataset(name, data=data)
    return path


def good_particles(rng, box=1.0):
    pos = rng.uniform(0.05 * box, 0.95 * box, (N, 3))
    vel = rng.normal(0, 0.1, (N, 3))
    ids = np.arange(1, N + 1, dtype=np.uint64)
    mass = np.full(N, 1.0 / N)
    return pos, vel, ids, mass


def run_config(ics="ics.hdf5", **over):
    cfg = {
        "ics": {"file": ics},
        "units": {"G": 1.0},
        "time": {"begin": 0.0, "end": 0.01, "dt": 0.005},
        "output": {"dir": "out", "times": [0.0, 0.01]},
        "gravity": {"softening": 0.05},
        "threads": 1,
    }
    for k, v in over.items():
        if v is None:
            cfg.pop(k, None)
        else:
            cfg[k] = v
    return cfg


def body():
    exe, _, scratch = c.args()
    rng = np.random.default_rng(3)
    good_ics = write_gadget_ics(f"{scratch}/good_ics.hdf5", *good_particles(rng))

    cases = []  # (name, setup(dir) -> argv after exe, [expected substrings])

    def case(name, expected):
        def deco(setup):
            cases.append((name, setup, expected))
            return setup
        return deco

    def std_dir(d, cfg=None, ics_src=good_ics):
        if ics_src:
            shutil.copy(ics_src, f"{d}/ics.hdf5")
        c.write_config(f"{d}/run.yaml", cfg or run_config())
        return f"{d}/run.yaml"

    def raw_config(d, text):
        shutil.copy(good_ics, f"{d}/ics.hdf5")
        with open(f"{d}/run.yaml", "w") as f:
            f.write(text)
        return f"{d}/run.yaml"

    VALID = ("ics: {file: ics.hdf5}\nunits: {G: 1.0}\noutput: {dir: out, times: [0.0, 0.01]}\n"
             "threads: 1\n")

    # --- configuration files ---
    @case("missing config file", ["does_not_exist.yaml", "not found"])
    def _(d):
        return ["run", f"{d}/does_not_exist.yaml"]

    @case("config is a directory", ["run.yaml", "directory"])
    def _(d):
        os.makedirs(f"{d}/run.yaml")
        return ["run", f"{d}/run.yaml"]

    @case("unparsable YAML", ["run.yaml", "YAML", "line"])
    def _(d):
        return ["run", raw_config(d, VALID + "time: {begin: 0, end: [0.01, dt: 0.005\n"
                                              "gravity: {softening: 0.05}\n")]

    @case("YAML that is not a mapping", ["run.yaml", "mapping"])
    def _(d):
        return ["run", raw_config(d, "- just\n- a list\n")]

    @case("misspelt key", ["run.yaml", "gravity.softning", "'softening'"])
    def _(d):
        cfg = run_config(gravity={"softning": 0.05})
        return ["run", std_dir(d, cfg)]

    @case("misspelt section", ["run.yaml", "gravty", "'gravity'"])
    def _(d):
        cfg = run_config(gravity=None)
        cfg["gravty"] = {"softening": 0.05}
        return ["run", std_dir(d, cfg)]

    @case("unknown section", ["run.yaml", "frobnicator"])
    def _(d):
        cfg = run_config()
        cfg["frobnicator"] = {"level": 3}
        return ["run", std_dir(d, cfg)]

    @case("wrong type", ["run.yaml", "time.dt", "abc"])
    def _(d):
        return ["run", std_dir(d, run_config(time={"begin": 0.0, "end": 0.01, "dt": "abc"}))]

    @case("wrong type (bool)", ["run.yaml", "gravity.enabled", "maybe"])
    def _(d):
        return ["run", std_dir(d, run_config(gravity={"softening": 0.05, "enabled": "maybe"}))]

    @case("section is not a mapping", ["run.yaml", "time"])
    def _(d):
        return ["run", std_dir(d, run_config(time=5))]

    @case("out of range (negative dt)", ["run.yaml", "time.dt", "-1"])
    def _(d):
        return ["run", std_dir(d, run_config(time={"begin": 0.0, "end": 0.01, "dt": -1}))]

    @case("out of range (zero dt)", ["run.yaml", "time.dt"])
    def _(d):
        return ["run", std_dir(d, run_config(time={"begin": 0.0, "end": 0.01, "dt": 0}))]

    @case("out of range (opening angle)", ["run.yaml", "gravity.opening_angle"])
    def _(d):
        return ["run", std_dir(d, run_config(gravity={"softening": 0.05, "opening_angle": 5}))]

    @case("out of range (negative softening)", ["run.yaml", "gravity.softening"])
    def _(d):
        return ["run", std_dir(d, run_config(gravity={"softening": -0.1}))]

    @case("end before begin", ["run.yaml", "time.end"])
    def _(d):
        return ["run", std_dir(d, run_config(time={"begin": 1.0, "end": 0.5, "dt": 0.01}))]

    @case("output time before begin", ["run.yaml", "output.times"])
    def _(d):
        return ["run", std_dir(d, run_config(output={"dir": "out", "times": [-1.0, 0.01]}))]

    @case("missing required key time.end", ["run.yaml", "time.end", "missing"])
    def _(d):
        return ["run", std_dir(d, run_config(time={"begin": 0.0, "dt": 0.005}))]

    @case("missing required key ics.file", ["run.yaml", "ics.file", "missing"])
    def _(d):
        return ["run", std_dir(d, run_config(ics=None))]

    @case("missing softening with gravity on", ["run.yaml", "gravity.softening"])
    def _(d):
        return ["run", std_dir(d, run_config(gravity={"enabled": True}))]

    @case("incomplete unit system", ["run.yaml", "units", "mass_in_g"])
    def _(d):
        return ["run", std_dir(d, run_config(units={"length_in_cm": 3.0857e21}))]

    # --- IC files ---
    @case("missing IC file", ["no_such_ics.hdf5"])
    def _(d):
        return ["run", std_dir(d, run_config(ics="no_such_ics.hdf5"), ics_src=None)]

    @case("truncated IC file", ["ics.hdf5"])
    def _(d):
        with open(good_ics, "rb") as f:
            data = f.read()
        with open(f"{d}/ics.hdf5", "wb") as f:
            f.write(data[: len(data) // 2])
        return ["run", std_dir(d, ics_src=None)]

    @case("non-HDF5 IC file (text)", ["ics.hdf5", "HDF5"])
    def _(d):
        with open(f"{d}/ics.hdf5", "w") as f:
            f.write("these are not initial conditions\n" * 100)
        return ["run", std_dir(d, ics_src=None)]

    @case("empty IC file", ["ics.hdf5"])
    def _(d):
        open(f"{d}/ics.hdf5", "w").close()
        return ["run", std_dir(d, ics_src=None)]

    @case("NaN coordinates", ["ics.hdf5", "Coordinates"])
    def _(d):
        pos, vel, ids, mass = good_particles(rng)
        pos[17, 1] = np.nan
        write_gadget_ics(f"{d}/ics.hdf5", pos, vel, ids, mass)
        return ["run", std_dir(d, ics_src=None)]

    @case("infinite velocities", ["ics.hdf5", "Velocities"])
    def _(d):
        pos, vel, ids, mass = good_particles(rng)
        vel[3, 0] = np.inf
        write_gadget_ics(f"{d}/ics.hdf5", pos, vel, ids, mass)
        return ["run", std_dir(d, ics_src=None)]

    @case("negative masses", ["ics.hdf5", "Masses"])
    def _(d):
        pos, vel, ids, mass = good_particles(rng)
        mass[5] = -mass[5]
        write_gadget_ics(f"{d}/ics.hdf5", pos, vel, ids, mass)
        return ["run", std_dir(d, ics_src=None)]

    @case("duplicate IDs", ["ics.hdf5", "ParticleIDs", "unique"])
    def _(d):
        pos, vel, ids, mass = good_particles(rng)
        ids[10] = ids[20]
        write_gadget_ics(f"{d}/ics.hdf5", pos, vel, ids, mass)
        return ["run", std_dir(d, ics_src=None)]

    @case("missing dataset (Velocities)", ["ics.hdf5", "Velocities"])
    def _(d):
        write_gadget_ics(f"{d}/ics.hdf5", *good_particles(rng), omit=("Velocities",))
        return ["run", std_dir(d, ics_src=None)]

    @case("missing Masses and MassTable 0", ["ics.hdf5", "Masses", "MassTable"])
    def _(d):
        write_gadget_ics(f"{d}/ics.hdf5", *good_particles(rng), omit=("Masses",))
        return ["run", std_dir(d, ics_src=None)]

    @case("missing /Header", ["ics.hdf5", "Header"])
    def _(d):
        pos, vel, ids, mass = good_particles(rng)
        with h5py.File(f"{d}/ics.hdf5", "w") as f:
            g = f.create_group("PartType1")
            g["Coordinates"], g["Velocities"], g["ParticleIDs"], g["Masses"] = pos, vel, ids, mass
        return ["run", std_dir(d, ics_src=None)]

    @case("header count larger than the datasets", ["ics.hdf5", "Coordinates"])
    def _(d):
        write_gadget_ics(f"{d}/ics.hdf5", *good_particles(rng), n_header=N + 5)
        return ["run", std_dir(d, ics_src=None)]

    @case("wrong dataset shape (N x 2)", ["ics.hdf5", "Coordinates"])
    def _(d):
        pos, vel, ids, mass = good_particles(rng)
        write_gadget_ics(f"{d}/ics.hdf5", pos[:, :2].copy(), vel, ids, mass)
        return ["run", std_dir(d, ics_src=None)]

    @case("positions outside the periodic box", ["ics.hdf5", "Coordinates", "box"])
    def _(d):
        pos, vel, ids, mass = good_particles(rng)
        pos[7, 2] = 1.5
        write_gadget_ics(f"{d}/ics.hdf5", pos, vel, ids, mass, box=1.0)
        cfg = run_config(box={"periodic": True}, gravity={"enabled": False})
        return ["run", std_dir(d, cfg, ics_src=None)]

    @case("negative positions in the periodic box", ["ics.hdf5", "Coordinates"])
    def _(d):
        pos, vel, ids, mass = good_particles(rng)
        pos[9, 0] = -0.01
        write_gadget_ics(f"{d}/ics.hdf5", pos, vel, ids, mass, box=1.0)
        cfg = run_config(box={"periodic": True}, gravity={"enabled": False})
        return ["run", std_dir(d, cfg, ics_src=None)]

    @case("periodic box of unknown size", ["box"])
    def _(d):
        cfg = run_config(box={"periodic": True}, gravity={"enabled": False})
        return ["run", std_dir(d, cfg)]  # good_ics has BoxSize 0

    # --- command line ---
    @case("--set without '='", ["time.dt"])
    def _(d):
        return ["run", std_dir(d), "--set", "time.dt"]

    @case("--set unknown key", ["gravity.softning", "'softening'"])
    def _(d):
        return ["run", std_dir(d), "--set", "gravity.softning=0.1"]

    @case("--set unknown section", ["grvity"])
    def _(d):
        return ["run", std_dir(d), "--set", "grvity.softening=0.1"]

    @case("--set bad value type", ["time.dt", "abc"])
    def _(d):
        return ["run", std_dir(d), "--set", "time.dt=abc"]

    @case("--set out of range", ["time.dt"])
    def _(d):
        return ["run", std_dir(d), "--set", "time.dt=-0.5"]

    @case("unknown subcommand", ["frobnicate"])
    def _(d):
        return ["frobnicate", std_dir(d)]

    @case("no subcommand", ["subcommand"])
    def _(d):
        return []

    @case("unknown option", ["--frobnicate"])
    def _(d):
        return ["run", std_dir(d), "--frobnicate"]

    @case("bad --threads value", ["--threads"])
    def _(d):
        return ["run", std_dir(d), "--threads", "zero"]

    @case("run without config or --restart", ["--restart"])
    def _(d):
        return ["run"]

    @case("--restart path that does not exist", ["--restart", "nowhere"])
    def _(d):
        return ["run", std_dir(d), "--restart", f"{d}/nowhere"]

    @case("--restart folder without checkpoints", ["--restart", "checkpoint"])
    def _(d):
        os.makedirs(f"{d}/empty")
        return ["run", std_dir(d), "--restart", f"{d}/empty"]

    @case("--restart a file that is not a checkpoint", ["good_ics.hdf5", "checkpoint"])
    def _(d):
        return ["run", std_dir(d), "--restart", good_ics]

    @case("accel with a missing snapshot", ["missing_snap.hdf5"])
    def _(d):
        return ["accel", std_dir(d), "--snapshot", f"{d}/missing_snap.hdf5", "--output",
                f"{d}/out/acc.hdf5", "--direct"]

    @case("accel without --output", ["--output"])
    def _(d):
        return ["accel", std_dir(d), "--snapshot", good_ics, "--direct"]

    @case("info on a missing file", ["nothing.hdf5"])
    def _(d):
        return ["info", f"{d}/nothing.hdf5"]

    @case("info on a text file", ["notes.txt", "HDF5"])
    def _(d):
        with open(f"{d}/notes.txt", "w") as f:
            f.write("hello\n")
        return ["info", f"{d}/notes.txt"]

    @case("ic with an unknown kind", ["spaghetti"])
    def _(d):
        return ["ic", "spaghetti", std_dir(d)]

    # --- SPH ghosts and adaptive steps ---
    def gas_file(path, with_density=True):
        n = 8
        with h5py.File(path, "w") as f:
            h = f.create_group("Header")
            h.attrs["NumPart_ThisFile"] = np.array([n, 0, 0, 0, 0, 0], dtype=np.uint64)
            h.attrs["NumPart_Total"] = np.array([n, 0, 0, 0, 0, 0], dtype=np.uint64)
            h.attrs["MassTable"] = np.zeros(6)
            g = f.create_group("PartType0")
            g["Coordinates"] = rng.uniform(0.1, 0.9, (n, 3))
            g["Velocities"] = np.zeros((n, 3))
            g["ParticleIDs"] = np.arange(1000, 1000 + n, dtype=np.uint64)
            g["Masses"] = np.full(n, 0.01)
            g["InternalEnergy"] = np.ones(n)
            if with_density:
                g["Density"] = np.ones(n)
                g["SmoothingLength"] = np.full(n, 0.1)
        return path

    # --- zoom record / replay ---
    @case("replay folder without boundary files", ["replay.dir", "no boundary_*.hdf5"])
    def _(d):
        os.makedirs(f"{d}/empty")
        return ["run", std_dir(d, run_config(replay={"dir": "empty"}))]

    @case("replay refine that is not a cube", ["replay.refine", "6"])
    def _(d):
        os.makedirs(f"{d}/b")
        return ["run", std_dir(d, run_config(replay={"dir": "b", "refine": 6}))]

    @case("unknown time interpolation", ["replay.time_interpolation", "quadratic"])
    def _(d):
        os.makedirs(f"{d}/b")
        return ["run", std_dir(d, run_config(replay={"dir": "b",
                                                     "time_interpolation": "quadratic"}))]

    @case("record size without centre", ["record.center"])
    def _(d):
        return ["run", std_dir(d, run_config(record={"size": 0.5}))]

    @case("record region outside the periodic box", ["record.center", "inside the periodic box"])
    def _(d):
        return ["run", std_dir(d, run_config(box={"size": 1.0, "periodic": True},
                                             record={"center": [0.9, 0.5, 0.5], "size": 0.5}))]

    @case("damaged boundary file", ["boundary_0000000000.hdf5"])
    def _(d):
        os.makedirs(f"{d}/b")
        with open(f"{d}/b/boundary_0000000000.hdf5", "wb") as f:
            f.write(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)
        return ["run", std_dir(d, run_config(replay={"dir": "b"}))]

    @case("ghosts file that does not exist", ["no_ghosts.hdf5"])
    def _(d):
        return ["run", std_dir(d, run_config(ghosts={"file": "no_ghosts.hdf5"}))]

    @case("ghosts that are not gas", ["ghosts.hdf5", "PartType0"])
    def _(d):
        shutil.copy(good_ics, f"{d}/ghosts.hdf5")
        return ["run", std_dir(d, run_config(ghosts={"file": "ghosts.hdf5"}))]

    @case("ghosts without densities", ["ghosts.hdf5", "Density"])
    def _(d):
        gas_file(f"{d}/ghosts.hdf5", with_density=False)
        return ["run", std_dir(d, run_config(ghosts={"file": "ghosts.hdf5"}))]

    @case("time.courant above 1", ["run.yaml", "time.courant"])
    def _(d):
        return ["run", std_dir(d, run_config(time={"end": 0.01, "dt": 0.005, "courant": 1.5}))]

    @case("time.dt_min not below time.dt", ["run.yaml", "time.dt_min"])
    def _(d):
        return ["run", std_dir(d, run_config(time={"end": 0.01, "dt": 0.005, "dt_min": 0.01}))]

    def sod_config(d, **sod):
        return c.write_config(f"{d}/ic.yaml", {"output": {"file": "out/ics.hdf5"}, "sod": sod})

    @case("ic sod with a negative density", ["ic.yaml", "sod.density_right"])
    def _(d):
        return ["ic", "sod", sod_config(d, density_right=-0.125)]

    @case("ic sod with a misspelt key", ["ic.yaml", "sod.presure_left", "'pressure_left'"])
    def _(d):
        return ["ic", "sod", sod_config(d, presure_left=1.0)]

    @case("ic sod with a box the lattice does not tile", ["ic.yaml", "sod.box", "Ly"])
    def _(d):
        return ["ic", "sod", sod_config(d, box=[1.0, 0.1, 0.125])]

    @case("ic sod with a box the right lattice does not tile", ["ic.yaml", "sod.box", "right"])
    def _(d):
        return ["ic", "sod", sod_config(d, box=[1.0, 0.1171875, 0.1171875])]

    @case("ic sod with the interface off the lattice", ["ic.yaml", "sod.interface"])
    def _(d):
        return ["ic", "sod", sod_config(d, interface=0.45)]

    @case("ic sod with the interface outside the box", ["ic.yaml", "sod.interface"])
    def _(d):
        return ["ic", "sod", sod_config(d, interface=1.5)]

    @case("ic sod with gamma 1", ["ic.yaml", "sod.gamma"])
    def _(d):
        return ["ic", "sod", sod_config(d, gamma=1.0)]

    # --- ic pancake ---
    @case("ic pancake with an unknown case", ["ic.yaml", "pancake.case", "tilted"])
    def _(d):
        return ["ic", "pancake", c.write_config(f"{d}/ic.yaml", {
            "output": {"file": "out/p.hdf5"}, "pancake": {"case": "sideways"}})]

    @case("ic pancake with a missing glass", ["no_glass.hdf5"])
    def _(d):
        return ["ic", "pancake", c.write_config(f"{d}/ic.yaml", {
            "output": {"file": "out/p.hdf5"}, "pancake": {"glass": "no_glass.hdf5"}})]

    @case("ic pancake on a glass without a box", ["pancake.glass", "BoxSize"])
    def _(d):
        shutil.copy(good_ics, f"{d}/glass.hdf5")
        return ["ic", "pancake", c.write_config(f"{d}/ic.yaml", {
            "output": {"file": "out/p.hdf5"}, "pancake": {"glass": "glass.hdf5"}})]

    def glass_config(d, **glass):
        return c.write_config(f"{d}/ic.yaml", {"output": {"file": "out/ics.hdf5"}, "glass": glass})

    @case("ic glass with both n and n_side", ["ic.yaml", "glass.n_side", "glass.n"])
    def _(d):
        return ["ic", "glass", glass_config(d, n=64, n_side=4)]

    @case("ic glass with an unknown species", ["ic.yaml", "glass.species", "stars"])
    def _(d):
        return ["ic", "glass", glass_config(d, n=64, species="stars")]

    @case("ic glass with u for dark matter", ["ic.yaml", "glass.u"])
    def _(d):
        return ["ic", "glass", glass_config(d, n=64, u=0.01)]

    @case("ic glass with one particle", ["ic.yaml", "glass.n"])
    def _(d):
        return ["ic", "glass", glass_config(d, n=1)]

    @case("ic glass with a negative box", ["ic.yaml", "glass.box"])
    def _(d):
        return ["ic", "glass", glass_config(d, n=64, box=-1.0)]

    @case("ic glass with a step beyond the stability limit", ["ic.yaml", "glass.step"])
    def _(d):
        return ["ic", "glass", glass_config(d, n=64, step=2.5)]

    @case("ic glass with a misspelt key", ["ic.yaml", "glass.max_step", "'max_steps'"])
    def _(d):
        return ["ic", "glass", glass_config(d, n=64, max_step=10)]

    # --- ic cosmo ---
    @case("ic cosmo with an odd grid", ["ic.yaml", "cosmo_ics.n", "even"])
    def _(d):
        return ["ic", "cosmo", c.write_config(f"{d}/ic.yaml", {
            "output": {"file": "out/c.hdf5"}, "cosmo_ics": {"n": 15}})]

    @case("ic cosmo with a missing spectrum table", ["no_pk.txt"])
    def _(d):
        return ["ic", "cosmo", c.write_config(f"{d}/ic.yaml", {
            "output": {"file": "out/c.hdf5"}, "cosmo_ics": {"n": 8, "table": "no_pk.txt"}})]

    @case("ic cosmo with a broken spectrum table", ["pk.txt", "line 2"])
    def _(d):
        with open(f"{d}/pk.txt", "w") as f:
            f.write("0.1 1.0\n0.2 -3\n")
        return ["ic", "cosmo", c.write_config(f"{d}/ic.yaml", {
            "output": {"file": "out/c.hdf5"}, "cosmo_ics": {"n": 8, "table": "pk.txt"}})]

    @case("ic cosmo ending before it begins", ["ic.yaml", "z_end"])
    def _(d):
        return ["ic", "cosmo", c.write_config(f"{d}/ic.yaml", {
            "output": {"file": "out/c.hdf5"}, "cosmo_ics": {"n": 8},
            "cosmology": {"z_begin": 10, "z_end": 20}})]

    def ic_config(d, section, values):
        return c.write_config(f"{d}/ic.yaml", {"output": {"file": "out/ics.hdf5"},
                                               section: values})

    @case("ic sedov heating more particles than the lattice has", ["ic.yaml", "sedov.heated"])
    def _(d):
        return ["ic", "sedov", ic_config(d, "sedov", {"n": 4, "heated": 65})]

    @case("ic sedov with a misspelt key", ["enrgy", "'energy'"])
    def _(d):
        return ["ic", "sedov", ic_config(d, "sedov", {"enrgy": 1.0})]

    @case("ic sedov with a negative density", ["sedov.density"])
    def _(d):
        return ["ic", "sedov", ic_config(d, "sedov", {"density": -1.0})]

    @case("ic evrard with zero radius", ["ic.yaml", "evrard.radius"])
    def _(d):
        return ["ic", "evrard", ic_config(d, "evrard", {"radius": 0.0})]

    @case("ic evrard with a non-integer particle count", ["evrard.n"])
    def _(d):
        return ["ic", "evrard", ic_config(d, "evrard", {"n": "many"})]

    @case("hydro.energy_equation not a known form", ["hydro.energy_equation", "sideways"])
    def _(d):
        cfg = run_config(hydro={"energy_equation": "sideways"})
        return ["run", std_dir(d, cfg)]

    # --- zoom pipelines (multizoom zoom): refused before any level runs ---
    def pipeline(d, text):
        std_dir(d, run_config(box={"size": 1.0, "periodic": False}))
        with open(f"{d}/pipe.yaml", "w") as f:
            f.write(text)
        return ["zoom", f"{d}/pipe.yaml"]

    LEVEL2 = "  - {config: run.yaml, region: {center: [0.5, 0.5, 0.5], size: 0.5}"

    @case("pipeline level ics as a mapping", ["pipe.yaml", "levels[1].ics", "mapping"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n" + LEVEL2 + ", ics: {file: x}}\n")

    @case("pipeline level whose output.dir is a list", ["run.yaml", "output.dir", "list"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n" + LEVEL2 +
                        ", set: [\"output.dir=[a, b]\"]}\n")

    @case("pipeline without levels", ["pipe.yaml", "levels"])
    def _(d):
        return pipeline(d, "stages: []\n")

    @case("pipeline with a misspelt level key", ["pipe.yaml", "levels[1].refin", "'refine'"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n" + LEVEL2 + ", refin: 8}\n")

    @case("pipeline level without region", ["pipe.yaml", "levels[1].region"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n  - {config: run.yaml}\n")

    @case("pipeline region of negative size", ["pipe.yaml", "levels[1].region.size"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n"
                        "  - {config: run.yaml, region: {center: 0.5, size: -0.5}}\n")

    @case("pipeline refine not a cube", ["pipe.yaml", "levels[1].refine", "cube"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n" + LEVEL2 + ", refine: 4}\n")

    @case("pipeline ics file missing", ["pipe.yaml", "levels[1].ics", "nothere.hdf5"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n" + LEVEL2 +
                        ", ics: nothere.hdf5}\n")

    @case("pipeline level config missing", ["pipe.yaml", "levels[0].config", "nope.yaml"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: nope.yaml}\n")

    @case("pipeline region on the first level", ["pipe.yaml", "levels[0].region"])
    def _(d):
        return pipeline(d, "levels:\n" + LEVEL2 + "}\n")

    @case("pipeline dt_ratio not 1/n", ["pipe.yaml", "levels[1].dt_ratio"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n" + LEVEL2 + ", dt_ratio: 0.4}\n")

    @case("pipeline region outside the previous one", ["pipe.yaml", "levels[2].region", "inside"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n" + LEVEL2 + "}\n"
                        "  - {config: run.yaml, region: {center: [0.8, 0.5, 0.5], size: 0.2}}\n")

    @case("pipeline levels sharing an output dir", ["pipe.yaml", "output.dir"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n" + LEVEL2 + "}\n")

    @case("pipeline override of an unknown key", ["run.yaml", "levels[1]", "gravity.softning"])
    def _(d):
        return pipeline(d, "levels:\n  - {config: run.yaml}\n" + LEVEL2 +
                        ", set: [gravity.softning=0.1, output.dir=out2]}\n")
    # --- comoving SPH: the combinations not available yet ---
    def gas_ics(path):
        with h5py.File(path, "w") as f:
            h = f.create_group("Header")
            counts = np.array([N, 0, 0, 0, 0, 0], dtype=np.uint64)
            h.attrs["NumPart_ThisFile"] = counts
            h.attrs["NumPart_Total"] = counts
            h.attrs["MassTable"] = np.zeros(6)
            h.attrs["BoxSize"] = 1.0
            g = f.create_group("PartType0")
            g["Coordinates"] = rng.uniform(0.05, 0.95, (N, 3))
            g["Velocities"] = np.zeros((N, 3))
            g["ParticleIDs"] = np.arange(1, N + 1, dtype=np.uint64)
            g["Masses"] = np.full(N, 1.0 / N)
            g["InternalEnergy"] = np.full(N, 1.0)
            g["Density"] = np.full(N, 1.0)
            g["SmoothingLength"] = np.full(N, 0.3)
        return path

    def comoving_config(d, **over):
        gas_ics(f"{d}/ics.hdf5")
        cfg = run_config(time={"dt": 0.001}, output={"dir": "out", "redshifts": [9]},
                         cosmology={"enabled": True, "hubble0": 1.0, "z_begin": 10, "z_end": 9},
                         **over)
        c.write_config(f"{d}/run.yaml", cfg)
        return f"{d}/run.yaml"

    @case("comoving SPH with the Balsara switch", ["run.yaml", "hydro.balsara", "comoving"])
    def _(d):
        return ["run", comoving_config(d, hydro={"balsara": True})]

    @case("comoving run with Courant steps", ["run.yaml", "time.courant", "comoving"])
    def _(d):
        cfg = comoving_config(d)
        cfg_text = open(cfg).read().replace('"dt": 0.001', '"dt": 0.001, "courant": 0.2')
        open(cfg, "w").write(cfg_text)
        return ["run", cfg]

    # --- issue 14: configurations and time grids ---
    @case("duplicate section", ["run.yaml", "'time'", "twice"])
    def _(d):
        return ["run", raw_config(d, VALID + "time: {end: 0.01, dt: 0.005}\n"
                                             "time: {end: 0.02, dt: 0.005}\n")]

    @case("duplicate key in a flow mapping", ["run.yaml", "gravity.softening", "twice"])
    def _(d):
        return ["run", raw_config(d, VALID + "time: {end: 0.01, dt: 0.005}\n"
                                             "gravity: {softening: 0.05, softening: -1}\n")]

    @case("non-scalar mapping key", ["run.yaml", "line 5", "key"])
    def _(d):
        return ["run", raw_config(d, VALID + "? [a, b]\n: 1\n")]

    @case("output.dir is a list", ["run.yaml", "output.dir"])
    def _(d):
        return ["run", std_dir(d, run_config(output={"dir": ["a", "b"], "times": [0.01]}))]

    @case("NUL inside a path", ["run.yaml", "ics.file", "NUL"])
    def _(d):
        return ["run", raw_config(d, 'ics: {file: "ics.hdf5\\0.txt"}\nunits: {G: 1.0}\n'
                                     "time: {end: 0.01, dt: 0.005}\nthreads: 1\n")]

    @case("config is a FIFO", ["run.yaml", "regular file"])
    def _(d):
        os.mkfifo(f"{d}/run.yaml")
        return ["run", f"{d}/run.yaml"]

    @case("t + dt == t at large t", ["run.yaml", "time.dt", "round"])
    def _(d):
        return ["run", std_dir(d, run_config(time={"begin": 1e20, "end": 1e20 + 1e6, "dt": 1.0},
                                             output={"dir": "out"}))]

    @case("dt = 1e-300", ["run.yaml", "time.dt"])
    def _(d):
        return ["run", std_dir(d, run_config(time={"begin": 0.0, "end": 0.01, "dt": 1e-300},
                                             output={"dir": "out"}))]

    # --- issue 14: HDF5 input read exactly ---
    def edit_ics(d, edit):
        shutil.copy(good_ics, f"{d}/ics.hdf5")
        with h5py.File(f"{d}/ics.hdf5", "r+") as f:
            edit(f)
        c.write_config(f"{d}/run.yaml", run_config())
        return ["run", f"{d}/run.yaml"]

    @case("zero-length /Header/Time", ["ics.hdf5", "Time", "expected one"])
    def _(d):
        def edit(f):
            del f["Header"].attrs["Time"]
            f["Header"].attrs.create("Time", np.zeros(0))
        return edit_ics(d, edit)

    @case("negative int64 ParticleID", ["ics.hdf5", "ParticleIDs", "-5"])
    def _(d):
        def edit(f):
            ids = f["PartType1/ParticleIDs"][...].astype(np.int64)
            ids[3] = -5
            del f["PartType1/ParticleIDs"]
            f["PartType1/ParticleIDs"] = ids
        return edit_ics(d, edit)

    @case("NumPart of 64.7", ["ics.hdf5", "NumPart_ThisFile", "64.7"])
    def _(d):
        def edit(f):
            f["Header"].attrs["NumPart_ThisFile"] = np.array([0, 64.7, 0, 0, 0, 0])
        return edit_ics(d, edit)

    @case("UnitLength_in_cm = 0", ["ics.hdf5", "UnitLength_in_cm"])
    def _(d):
        def edit(f):
            u = f.create_group("Units")
            u.attrs["UnitLength_in_cm"] = 0.0
            u.attrs["UnitMass_in_g"] = 1.989e43
            u.attrs["UnitVelocity_in_cm_per_s"] = 1e5
        return edit_ics(d, edit)

    @case("int8 Phase of -1", ["ics.hdf5", "Phase", "-1"])
    def _(d):
        gas_ics(f"{d}/ics.hdf5")
        with h5py.File(f"{d}/ics.hdf5", "r+") as f:
            ph = np.zeros(N, dtype=np.int8)
            ph[7] = -1
            f["PartType0/Phase"] = ph
        c.write_config(f"{d}/run.yaml", run_config())
        return ["run", f"{d}/run.yaml"]

    @case("ICs are a FIFO", ["ics.hdf5", "regular file"])
    def _(d):
        os.mkfifo(f"{d}/ics.hdf5")
        c.write_config(f"{d}/run.yaml", run_config())
        return ["run", f"{d}/run.yaml"]

    @case("info on a FIFO", ["pipe.hdf5", "regular file"])
    def _(d):
        os.mkfifo(f"{d}/pipe.hdf5")
        return ["info", f"{d}/pipe.hdf5"]

    @case("ic plummer larger than memory", ["plummer.n", "memory"])
    def _(d):
        c.write_config(f"{d}/ic.yaml", {"output": {"file": "out/ics.hdf5"},
                                        "plummer": {"n": 2000000000000}})
        return ["ic", "plummer", f"{d}/ic.yaml"]

    # --- issue 14: replay input of one parent run only; resume of a recording ---
    def record_parent(name, **over):
        """A recording parent run (4 steps, a boundary file every 2 steps); its boundary folder."""
        pd = f"{scratch}/{name}"
        os.makedirs(pd)
        shutil.copy(good_ics, f"{pd}/ics.hdf5")
        cfg = run_config(time={"begin": 0.0, "end": 0.02, "dt": 0.005},
                         box={"size": 1.0, "periodic": True},
                         record={"center": [0.5, 0.5, 0.5], "size": 0.5},
                         checkpoint={"every_steps": 2}, **over)
        c.write_config(f"{pd}/run.yaml", cfg)
        c.run_ok([exe, "run", f"{pd}/run.yaml"], cwd=pd, quiet=True)
        files = sorted(glob.glob(f"{pd}/out/boundary/boundary_*.hdf5"))
        c.check(len(files) >= 2, f"{name}: {len(files)} boundary files, expected 2 or more")
        return files

    parent_a = record_parent("parent_a")
    parent_g = record_parent("parent_g", units={"G": 2.0})
    parent_s = record_parent("parent_s", gravity={"softening": 0.04})

    def mixed_replay(d, first, second):
        os.makedirs(f"{d}/b")
        shutil.copy(first[0], f"{d}/b/")
        for f in second[1:]:
            shutil.copy(f, f"{d}/b/")
        return ["run", std_dir(d, run_config(box={"size": 1.0, "periodic": True},
                                             replay={"dir": "b"}))]

    @case("boundary files of parents with different G", ["boundary_", "unit system or G",
                                                         "two parent runs"])
    def _(d):
        return mixed_replay(d, parent_a, parent_g)

    @case("boundary files of parents with different softening", ["boundary_", "softening",
                                                                  "two parent runs"])
    def _(d):
        return mixed_replay(d, parent_a, parent_s)

    @case("boundary file with a NaN parent time step", ["boundary_", "ParentTimeStep"])
    def _(d):
        os.makedirs(f"{d}/b")
        for f in parent_a:
            shutil.copy(f, f"{d}/b/")
        with h5py.File(sorted(glob.glob(f"{d}/b/*.hdf5"))[0], "r+") as f:
            f["Header"].attrs["ParentTimeStep"] = np.nan
        return ["run", std_dir(d, run_config(box={"size": 1.0, "periodic": True},
                                             replay={"dir": "b"}))]

    @case("resume with an unreadable boundary file written before the checkpoint",
          ["boundary_0000000000.hdf5", "before the checkpoint"])
    def _(d):
        src = os.path.dirname(os.path.dirname(os.path.dirname(parent_a[0])))
        shutil.copytree(src, f"{d}/p")
        with open(f"{d}/p/out/boundary/boundary_0000000000.hdf5", "wb") as f:
            f.write(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)
        ckpt = sorted(glob.glob(f"{d}/p/out/checkpoints/checkpoint_*.hdf5"))[-1]
        return ["run", f"{d}/p/run.yaml", "--restart", ckpt, "--set", "time.end=0.03"]

    @case("record region outside an isolated box", ["record.center", "inside the box"])
    def _(d):
        return ["run", std_dir(d, run_config(box={"size": 1.0, "periodic": False},
                                             record={"center": [0.95, 0.5, 0.5], "size": 0.5}))]

    @case("record region larger than an isolated box", ["record.center", "inside the box"])
    def _(d):
        return ["run", std_dir(d, run_config(box={"size": 1.0, "periodic": False},
                                             record={"center": [0.5, 0.5, 0.5], "size": 2.0}))]

    # --- issue 14: restart checkpoints validated like ICs ---
    ckpt_src = f"{scratch}/ckpt_src"
    os.makedirs(ckpt_src)
    shutil.copy(good_ics, f"{ckpt_src}/ics.hdf5")
    c.write_config(f"{ckpt_src}/run.yaml", run_config())
    c.run_ok([exe, "run", f"{ckpt_src}/run.yaml"], cwd=ckpt_src, quiet=True)
    good_ckpt = sorted(glob.glob(f"{ckpt_src}/out/checkpoints/checkpoint_*.hdf5"))[-1]

    def edit_ckpt(d, edit):
        shutil.copy(good_ics, f"{d}/ics.hdf5")
        c.write_config(f"{d}/run.yaml", run_config(time={"begin": 0.0, "end": 0.02, "dt": 0.005}))
        path = f"{d}/checkpoint_0000000002.hdf5"
        shutil.copy(good_ckpt, path)
        with h5py.File(path, "r+") as f:
            edit(f)
        return ["run", f"{d}/run.yaml", "--restart", path]

    def replace(f, name, data):
        del f[name]
        f[name] = data

    @case("checkpoint with a NaN position", ["checkpoint_0000000002.hdf5", "/Particles/x"])
    def _(d):
        return edit_ckpt(d, lambda f: replace(f, "Particles/x",
                                              np.where(np.arange(N) == 4, np.nan,
                                                       f["Particles/x"][...])))

    @case("checkpoint with a negative mass", ["checkpoint_0000000002.hdf5", "mass", "positive"])
    def _(d):
        return edit_ckpt(d, lambda f: replace(f, "Particles/mass", -f["Particles/mass"][...]))

    @case("checkpoint with duplicate IDs", ["checkpoint_0000000002.hdf5", "/Particles/id", "more than once"])
    def _(d):
        def edit(f):
            ids = f["Particles/id"][...]
            ids[1] = ids[0]
            replace(f, "Particles/id", ids)
        return edit_ckpt(d, edit)

    @case("checkpoint with zero particles", ["checkpoint_0000000002.hdf5", "no particles"])
    def _(d):
        def edit(f):
            for k in list(f["Particles"].keys()):
                replace(f, f"Particles/{k}", f[f"Particles/{k}"][:0])
        return edit_ckpt(d, edit)

    @case("checkpoint with an unknown particle type", ["checkpoint_0000000002.hdf5", "type", "9"])
    def _(d):
        def edit(f):
            t = f["Particles/type"][...]
            t[2] = 9
            replace(f, "Particles/type", t)
        return edit_ckpt(d, edit)

    @case("checkpoint with a negative step", ["checkpoint_0000000002.hdf5", "Step", "-3"])
    def _(d):
        def edit(f):
            f["State"].attrs["Step"] = np.int64(-3)
        return edit_ckpt(d, edit)

    @case("checkpoint with a NaN time", ["checkpoint_0000000002.hdf5", "Time", "finite"])
    def _(d):
        def edit(f):
            f["State"].attrs["Time"] = np.nan
        return edit_ckpt(d, edit)

    failures = []
    for i, (name, setup, expected) in enumerate(cases):
        d = f"{scratch}/case{i:02d}"
        os.makedirs(d)
        argv = setup(d)
        # Address space capped at 8 GiB: no bad input needs more, and a failed memory check
        # then ends in an allocation failure instead of taking the machine's memory.
        r = c.run([exe] + argv, cwd=d, timeout=120, quiet=True, preexec=c.limit_memory(8))
        problems = []
        if r.rc != 2:
            problems.append(f"exit status {r.rc}, expected 2")
        missing = [s for s in expected if s not in r.err]
        if missing:
            problems.append(f"stderr lacks {missing}")
        if c.crash_markers(r.err + r.out):
            problems.append(f"crash markers {c.crash_markers(r.err + r.out)}")
        left = glob.glob(f"{d}/out/**/snapshot_*", recursive=True) + \
            glob.glob(f"{d}/out/**/*.tmp", recursive=True) + glob.glob(f"{d}/out/acc.hdf5") + \
            glob.glob(f"{d}/out/ics.hdf5")
        if left:
            problems.append(f"files left: {left}")
        first = r.err.strip().splitlines()[0] if r.err.strip() else "(empty stderr)"
        print(f"[{'ok' if not problems else 'FAIL'}] {name}: rc {r.rc}: {first}")
        if problems:
            failures.append(f"{name}: {'; '.join(problems)}\n{r.describe()}")

    # Control: the same setup, valid, succeeds and writes its outputs.
    d = f"{scratch}/valid"
    os.makedirs(d)
    r = c.run([exe, "run", std_dir(d)], cwd=d, timeout=120)
    if r.rc != 0:
        failures.append(f"valid run: exit status {r.rc}\n{r.describe()}")
    else:
        for f in ("snapshot_0000.hdf5", "snapshot_0001.hdf5", "timeline.csv", "used_parameters.yaml"):
            if not os.path.isfile(f"{d}/out/{f}"):
                failures.append(f"valid run did not write out/{f}")
        if c.crash_markers(r.err):
            failures.append(f"valid run: crash markers in stderr:\n{r.err}")
    print(f"[{'ok' if r.rc == 0 else 'FAIL'}] valid run: rc {r.rc}")

    c.check(not failures, f"{len(failures)} of {len(cases) + 1} cases failed:\n\n" +
            "\n\n".join(failures))
    print(f"all {len(cases)} bad-input cases refused with exit status 2; valid control run ok")


if __name__ == "__main__":
    c.main(body)
