"""Shared helpers for the integration tests: they drive the multizoom executable end to end.

Every test script is called as
    test_X.py MULTIZOOM_EXE DATA_DIR SCRATCH_DIR
(see CMakeLists.txt). SCRATCH_DIR is emptied first. Configurations are written as YAML whose
sections are JSON flow mappings (valid YAML), so that no YAML library is needed here.
"""

import csv
import json
import os
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np


class TestFailure(AssertionError):
    pass


def check(cond, msg):
    """Raises TestFailure(msg) unless cond holds."""
    if not cond:
        raise TestFailure(msg)


def args():
    """(exe, data_dir, scratch_dir) from the command line; scratch_dir is emptied and created.
    Further arguments (sys.argv[4:]) are the test's own."""
    if len(sys.argv) < 4:
        sys.exit(f"usage: {sys.argv[0]} MULTIZOOM_EXE DATA_DIR SCRATCH_DIR [ARGS]")
    exe, data, scratch = (os.path.abspath(a) for a in sys.argv[1:4])
    check(os.access(exe, os.X_OK), f"{exe}: not an executable")
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    return exe, data, scratch


class Result:
    def __init__(self, cmd, rc, out, err, wall):
        self.cmd, self.rc, self.out, self.err, self.wall = cmd, rc, out, err, wall

    def describe(self):
        return (f"command: {' '.join(self.cmd)}\nexit status: {self.rc}\n"
                f"--- stdout ---\n{self.out[-4000:]}\n--- stderr ---\n{self.err[-4000:]}")


def limit_memory(gib):
    """A preexec_fn for run(): caps the child's address space at gib GiB (RLIMIT_AS), so that a
    test of a memory check cannot take the machine's memory when the check fails."""
    def pre():
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (gib << 30, gib << 30))
    return pre


def run(cmd, cwd=None, timeout=600, env=None, quiet=False, preexec=None):
    """Runs cmd (a list), returns a Result with text stdout/stderr and the wall time."""
    cmd = [str(c) for c in cmd]
    if not quiet:
        print("$", " ".join(cmd), flush=True)
    e = dict(os.environ)
    if env:
        e.update(env)
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=e,
                           preexec_fn=preexec)
    except subprocess.TimeoutExpired as ex:
        raise TestFailure(f"timed out after {timeout} s: {' '.join(cmd)}\n"
                          f"stderr so far: {ex.stderr!r}") from None
    return Result(cmd, p.returncode, p.stdout, p.stderr, time.monotonic() - t0)


def run_ok(cmd, **kw):
    """Runs cmd and requires exit status 0."""
    r = run(cmd, **kw)
    check(r.rc == 0, "expected exit status 0\n" + r.describe())
    return r


def write_config(path, sections):
    """Writes a configuration: {section: {key: value}} or {top_key: value}."""
    with open(path, "w") as f:
        for name, value in sections.items():
            f.write(f"{name}: {json.dumps(value)}\n")
    return path


def make_plummer(exe, directory, n, seed=7, G=1.0, name="ics.hdf5"):
    """Writes an equilibrium Plummer sphere with `multizoom ic plummer`; returns the file path."""
    os.makedirs(directory, exist_ok=True)
    cfg = write_config(os.path.join(directory, f"ic_{name}.yaml"),
                       {"output": {"file": name}, "plummer": {"n": n, "seed": seed},
                        "units": {"G": G}})
    run_ok([exe, "ic", "plummer", cfg], quiet=True)
    path = os.path.join(directory, name)
    check(os.path.isfile(path), f"ic plummer did not write {path}")
    return path


def read_timeline(path):
    """timeline.csv as (header list, list of row lists of strings) and a dict of float columns."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    check(len(rows) >= 2, f"{path}: no data rows")
    header, data = rows[0], rows[1:]
    for i, r in enumerate(data):
        check(len(r) == len(header), f"{path}: row {i + 1} has {len(r)} fields, header {len(header)}")
    cols = {h: np.array([float(r[j]) for r in data]) for j, h in enumerate(header)}
    return header, data, cols


def conservation(path):
    """(time, |E - E0| / |E0| per row, max |p - p0| / max sum m|v|) from a timeline.csv."""
    _, _, tl = read_timeline(path)
    E = tl["E_total"]
    pm = np.stack([tl["p_x"], tl["p_y"], tl["p_z"]], axis=1)
    dp = np.max(np.linalg.norm(pm - pm[0], axis=1)) / max(tl["sum_m_abs_v"].max(), 1e-300)
    return tl["time"], np.abs(E - E[0]) / abs(E[0]), dp


def read_particles(path, ptype=1):
    """Datasets of /PartType<ptype> sorted by ParticleIDs, as a dict of numpy arrays."""
    with h5py.File(path, "r") as f:
        g = f[f"PartType{ptype}"]
        d = {k: g[k][...] for k in g.keys()}
    order = np.argsort(d["ParticleIDs"], kind="stable")
    return {k: v[order] for k, v in d.items()}


def positions_by_id(path, ptype):
    """{ParticleID: position} of /PartType<ptype> of a snapshot."""
    with h5py.File(path, "r") as f:
        g = f[f"PartType{ptype}"]
        return dict(zip(g["ParticleIDs"][:].tolist(), g["Coordinates"][:]))


def zoom_position_difference(ref_dir, child_dir, snap, ptype):
    """(median, 90th percentile, count) of |x_child - x_ref| in snapshot `snap` over the particles
    of the child present in its first snapshot and in `snap` (the identity zoom tests)."""
    p = positions_by_id(os.path.join(ref_dir, snap), ptype)
    c0 = positions_by_id(os.path.join(child_dir, "snapshot_0000.hdf5"), ptype)
    ce = positions_by_id(os.path.join(child_dir, snap), ptype)
    ids = [i for i in c0 if i in ce]
    check(len(ids) > 100, f"{child_dir}: only {len(ids)} particles stayed inside")
    d = np.array([np.linalg.norm(ce[i] - p[i]) for i in ids])
    return float(np.median(d)), float(np.percentile(d, 90)), len(ids)


def header(path):
    with h5py.File(path, "r") as f:
        return dict(f["Header"].attrs)


def plummer_potential_energy(x, m, G, eps):
    """sum over pairs i<j of -G m_i m_j / sqrt(r_ij^2 + eps^2), direct O(N^2) in numpy."""
    n = len(m)
    total = 0.0
    block = 512
    for s in range(0, n, block):
        xs = x[s:s + block]
        d = xs[:, None, :] - x[None, :, :]
        r = np.sqrt(np.einsum("ijk,ijk->ij", d, d) + eps * eps)
        w = m[s:s + block, None] * m[None, :] / r
        idx_i = np.arange(s, min(s + block, n))[:, None]
        idx_j = np.arange(n)[None, :]
        total += np.sum(np.where(idx_j > idx_i, w, 0.0))
    return -G * total


CRASH_MARKERS = ("Traceback", "terminate called", "Segmentation fault", "core dumped", "Aborted",
                 "AddressSanitizer", "runtime error:", "HDF5-DIAG")


def crash_markers(text):
    return [m for m in CRASH_MARKERS if m in text]


def main(body):
    """Runs body(), prints PASS/FAIL; exit status 0 on success, 1 on a failed check."""
    t0 = time.monotonic()
    try:
        body()
    except TestFailure as e:
        print(f"FAIL: {e}", flush=True)
        sys.exit(1)
    print(f"PASS ({time.monotonic() - t0:.1f} s)", flush=True)



def write_gas_ics(path, pos, vel, mass, u, box, phase=None, metallicity=None):
    """Writes an IC file of gas only (PartType0) in the GADGET-4 layout: positions, velocities,
    masses, specific energies, IDs 1..n, and the multiphase datasets Phase and Metallicity when
    given; a cubic box of side `box` (0: open). Returns path."""
    n = len(mass)
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        counts = np.array([n, 0, 0, 0, 0, 0], dtype=np.uint64)
        h.attrs["NumPart_ThisFile"] = counts
        h.attrs["NumPart_Total"] = counts
        h.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.uint64)
        h.attrs["MassTable"] = np.zeros(6)
        h.attrs["BoxSize"] = float(box)
        h.attrs["Time"] = 0.0
        h.attrs["Redshift"] = 0.0
        h.attrs["NumFilesPerSnapshot"] = np.int32(1)
        g = f.create_group("PartType0")
        g.create_dataset("Coordinates", data=pos)
        g.create_dataset("Velocities", data=vel)
        g.create_dataset("ParticleIDs", data=np.arange(1, n + 1, dtype=np.uint64))
        g.create_dataset("Masses", data=mass)
        g.create_dataset("InternalEnergy", data=u)
        if phase is not None:
            g.create_dataset("Phase", data=np.asarray(phase, dtype=np.uint8))
        if metallicity is not None:
            g.create_dataset("Metallicity", data=metallicity)
    return path
