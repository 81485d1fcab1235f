#!/usr/bin/python3
"""Bit-for-bit comparison of two multizoom executables on a set of small runs.

Usage:
    bench/compare_builds.py OLD NEW [--work DIR] [--keep] [--only CASE...] [--list]

OLD and NEW are multizoom executables (or wrapper scripts). For every case the initial conditions
are made ONCE, with OLD (`multizoom ic ...`), then OLD and NEW each run the same configurations on
them, one after the other, with OMP_NUM_THREADS=2 and OMP_WAIT_POLICY=passive (configurations set no
`threads`, so the environment decides). Both binaries run in the same folder, DIR/CASE/run, which is
renamed to DIR/CASE/old (or new) when they are done: every absolute path a run writes into its files
(the boundary files' ParentConfiguration, the pipeline's generated level configurations, the stored
configuration of checkpoints) is then the same for both, and only what the code computes can differ.

Compared, for every output folder of the case (bit for bit, no tolerance):
  - every snapshot_*.hdf5 and every other *.hdf5 in the folder: the same groups, datasets and
    attributes (root, groups and datasets), datasets and attributes identical in dtype, shape and
    bits (a bitwise comparison of the raw values: NaN-safe, and -0.0 differs from 0.0); the first
    differing index, the number of differing elements and the largest |difference| are reported;
  - the files in boundary/ (the zoom recording), the same way;
  - zoom_level_done (the pipeline's summary of a level): every key except wall_s (and
    config_fingerprint, a hash of the configuration, when used_parameters.yaml passes the check
    below);
  - used_parameters.yaml: every key OLD recorded is in NEW with the same value (NEW may add the
    sections of modules registered since; a note names them);
  - timeline.csv and zoom.csv: the same header, the same rows, every field equal as a number
    (exactly; text fields as text), except the columns whose header mentions wall time ('wall');
  - checkpoints/: the same checkpoint file names, and the newest checkpoint's datasets (all of
    them: /Particles, /Ghosts, ...) that exist in both files; datasets or groups present in one file
    only are listed as a note, not a failure (the checkpoint layout may gain groups). Checkpoint
    attributes (wall seconds, configuration, code version) are not compared.
Attributes named `CodeVersion` (the git revision) are exempt everywhere (a note when they differ).
Attributes holding a run's configuration as YAML (`ParentConfiguration` of boundary files): NEW must
record every key OLD recorded with the same value, and may add sections (a module registered since,
with its defaults: a note names them).
Other files (generated YAML, logs) are compared as bytes and listed as notes when they differ.

The cases (`--list` prints them; `--only` picks some by name):
  plummer_direct  Plummer sphere, direct summation          plummer_tree  the same with the tree
  restart         tree Plummer checkpointing every 25 steps; NEW also stopped early and restarted
                  from a middle checkpoint (`run --restart CKPT --set time.end=...`), compared with
                  NEW's unbroken run (and its carried-over timeline rows checked: did it restart?)
  evrard          Evrard collapse (SPH + tree gravity)       sod  Sod shock tube (SPH only)
  courant         Sedov blast with adaptive Courant steps (time.courant = 0.2)
  identity_zoom   gravity-only pancake parent recording a sub-box, and a child replaying it
  comoving        Zel'dovich ICs with gas, comoving SPH + periodic tree gravity, z = 45 to 10
  pancake_zoom    `multizoom zoom` of examples/pancake at its smallest resolution (12^3 / 24^3):
                  the low-resolution level recording, the zoom from the high-resolution ICs
  zoom_from_parent  a 2-level `multizoom zoom` of a 12^3 lattice pancake, ics: from_parent, refine 8
Together about 2.5 minutes for both binaries on two cores (pancake_zoom about half of it).

A table `case | files compared | result | seconds (ICs, OLD, NEW)` ends the output. Exit status: 0
when every case is identical, 1 when any differs or fails to run, 2 on bad usage. Work folders
(default /tmp/compare_builds/CASE) are removed after an identical case unless --keep; a case that
differs or fails is always kept (its path is printed). Each command's output is in
DIR/CASE/{old,new}/logs/.

Use it to prove that a refactoring changes no result:
    bench/compare_builds.py /path/to/old/build/multizoom build/multizoom
and, as a check of the tool itself, compare a binary with itself (all identical) and with a
wrapper that perturbs something, e.g. gravity.softening by 1 ulp in the run configuration of
plummer_direct (must differ). Changing the thread count is no such check: multizoom's results do
not depend on it (OMP_NUM_THREADS=1 against 2 gives identical outputs in every case here).
Needs Python 3 with numpy and h5py (Debian's python3-numpy, python3-h5py).
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

ENV = {"OMP_NUM_THREADS": "2", "OMP_WAIT_POLICY": "passive"}
COMMAND_TIMEOUT = 900  # seconds, per multizoom command
EXEMPT_ATTRS = {"CodeVersion"}
# Attributes holding a run's whole configuration as YAML text: NEW may record sections that OLD did
# not know (a module added with its defaults, off); every key OLD recorded must be in NEW with the
# same value.
CONFIG_ATTRS = {"ParentConfiguration", "Configuration"}


def config_superset(a, b):
    """'' when the YAML text b holds every key of a with the same value (new sections allowed and
    named in a note), else the first difference."""
    import yaml
    ta, tb = yaml.safe_load(_text(a)) or {}, yaml.safe_load(_text(b)) or {}
    added = sorted(k for k in tb if k not in ta)

    def walk(x, y, path):
        if isinstance(x, dict):
            if not isinstance(y, dict):
                return f"{path}: a mapping in OLD, {y!r} in NEW"
            for k in x:
                if k not in y:
                    return f"{path}.{k}: only in OLD"
                m = walk(x[k], y[k], f"{path}.{k}")
                if m:
                    return m
            return ""
        return "" if x == y else f"{path}: {x!r} in OLD, {y!r} in NEW"

    return walk(ta, tb, ""), added


def _text(v):
    if isinstance(v, (bytes, np.bytes_)):
        return bytes(v).decode()
    if isinstance(v, np.ndarray):
        return _text(v.item())
    return str(v)
MAX_DETAILS = 8  # differences listed per file


class CaseError(Exception):
    """A command failed: the case cannot be compared."""


# ------------------------------------------------------------------------------------------------
# Running

def write_config(path, sections):
    """A configuration as YAML whose values are JSON flow mappings (valid YAML)."""
    with open(path, "w") as f:
        for name, value in sections.items():
            f.write(f"{name}: {json.dumps(value)}\n")
    return path


class Side:
    """One binary running a case in a folder: commands are logged under FOLDER/logs/."""

    def __init__(self, label, exe, root, ics):
        self.label, self.exe, self.root, self.ics = label, exe, root, ics
        self.n = 0
        self.logs = os.path.join(root, "logs")
        os.makedirs(self.logs, exist_ok=True)

    def path(self, *p):
        return os.path.join(self.root, *p)

    def config(self, name, sections):
        return write_config(self.path(name), sections)

    def __call__(self, *args, cwd=None):
        """Runs `EXE args...` (cwd: the case folder); raises CaseError on a non-zero exit."""
        cmd = [self.exe] + [str(a) for a in args]
        self.n += 1
        log = os.path.join(self.logs, f"{self.n:02d}_{args[0]}.log")
        env = dict(os.environ)
        env.update(ENV)
        t0 = time.monotonic()
        with open(log, "w") as f:
            f.write("$ " + " ".join(cmd) + "\n")
            f.flush()
            try:
                p = subprocess.run(cmd, cwd=cwd or self.root, env=env, stdout=f,
                                   stderr=subprocess.STDOUT, timeout=COMMAND_TIMEOUT)
            except subprocess.TimeoutExpired:
                raise CaseError(f"{self.label}: timed out after {COMMAND_TIMEOUT} s: "
                                f"{' '.join(cmd)} (log {log})") from None
        wall = time.monotonic() - t0
        with open(log) as f:
            text = f.read()
        if p.returncode != 0:
            tail = "\n      ".join(text.strip().splitlines()[-6:])
            raise CaseError(f"{self.label}: exit status {p.returncode}: {' '.join(cmd)}\n"
                            f"      {tail}\n      (log {log})")
        return text, wall


# ------------------------------------------------------------------------------------------------
# Comparing

class Report:
    """Differences (failures) and notes of one case."""

    def __init__(self):
        self.diffs, self.notes, self.files, self.error = [], [], 0, False

    def diff(self, msg):
        self.diffs.append(msg)

    def note(self, msg):
        self.notes.append(msg)


def _flat(a):
    return np.array(a, copy=True).reshape(-1)


def compare_values(a, b):
    """None when a and b (numpy values, str or bytes) are identical bit for bit, else a message."""
    if isinstance(a, h5py.Empty) or isinstance(b, h5py.Empty):
        same = (isinstance(a, h5py.Empty) and isinstance(b, h5py.Empty) and a.dtype == b.dtype)
        return None if same else f"{a!r} != {b!r}"
    if isinstance(a, (str, bytes)) or isinstance(b, (str, bytes)):
        if type(a) is type(b) and a == b:
            return None
        ra, rb = repr(a), repr(b)
        return f"{ra[:120]} != {rb[:120]}"
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype:
        return f"dtype {a.dtype} != {b.dtype}"
    if a.shape != b.shape:
        return f"shape {a.shape} != {b.shape}"
    fa, fb = _flat(a), _flat(b)
    if a.dtype.kind == "O":  # variable-length strings
        neq = np.array([not (type(x) is type(y) and x == y) for x, y in zip(fa, fb)], dtype=bool)
    else:
        size = a.dtype.itemsize
        if size == 0:
            return None
        neq = (fa.view(np.uint8).reshape(fa.size, size)
               != fb.view(np.uint8).reshape(fb.size, size)).any(axis=1)
    if not neq.any():
        return None
    first = int(np.argmax(neq))
    index = tuple(int(i) for i in np.unravel_index(first, a.shape)) if a.shape else ()
    msg = f"{int(neq.sum())} of {fa.size} elements differ, first at index {index}: " \
          f"{fa[first]!r} != {fb[first]!r}"
    if a.dtype.kind in "biufc":
        xa = fa[neq].astype(np.complex128 if a.dtype.kind == "c" else np.float64)
        xb = fb[neq].astype(xa.dtype)
        fin = np.isfinite(xa) & np.isfinite(xb)
        if fin.any():
            msg += f"; max |diff| {np.max(np.abs(xa[fin] - xb[fin])):.6g}"
        if (~fin).any():
            msg += f"; {int((~fin).sum())} differing non-finite"
        if a.dtype.kind in "fc" and np.array_equal(a, b, equal_nan=True):
            msg += " (equal as numbers: signed zeros or NaN payloads differ)"
    return msg


def _read_attr(obj, k):
    try:
        return obj.attrs[k]
    except Exception as e:  # an attribute h5py cannot read: compare its error
        return f"<unreadable attribute: {e}>"


def _objects(f):
    objs = {"/": f}
    f.visititems(lambda name, obj: objs.__setitem__("/" + name, obj))
    return objs


def _kind(obj):
    return "dataset" if isinstance(obj, h5py.Dataset) else "group"


def compare_h5(pa, pb, rep, label, checkpoint=False):
    """Compares two HDF5 files. checkpoint=True: only datasets present in both (attributes are
    not compared); the others are notes."""
    rep.files += 1
    found = []
    try:
        fa, fb = h5py.File(pa, "r"), h5py.File(pb, "r")
    except OSError as e:
        rep.diff(f"{label}: cannot open: {e}")
        return
    with fa, fb:
        oa, ob = _objects(fa), _objects(fb)
        only_a = sorted(set(oa) - set(ob))
        only_b = sorted(set(ob) - set(oa))
        for names, side in ((only_a, "OLD"), (only_b, "NEW")):
            for n in names:
                msg = f"{label}: {_kind((oa if side == 'OLD' else ob)[n])} {n} only in {side}"
                (rep.note if checkpoint else found.append)(msg)
        for name in sorted(set(oa) & set(ob)):
            a, b = oa[name], ob[name]
            if _kind(a) != _kind(b):
                found.append(f"{label}: {name} is a {_kind(a)} in OLD, a {_kind(b)} in NEW")
                continue
            if isinstance(a, h5py.Dataset):
                try:
                    va, vb = a[()], b[()]
                except Exception as e:
                    va = vb = None
                    found.append(f"{label}: dataset {name} unreadable: {e}")
                if va is not None:
                    m = compare_values(va, vb)
                    if m:
                        found.append(f"{label}: dataset {name}: {m}")
            if checkpoint:
                continue
            ka, kb = set(a.attrs.keys()), set(b.attrs.keys())
            for k in sorted(ka ^ kb):
                found.append(f"{label}: attribute {name}@{k} only in {'OLD' if k in ka else 'NEW'}")
            for k in sorted(ka & kb):
                m = compare_values(_read_attr(a, k), _read_attr(b, k))
                if m and k in CONFIG_ATTRS:
                    diff, added = config_superset(_read_attr(a, k), _read_attr(b, k))
                    if diff:
                        found.append(f"{label}: attribute {name}@{k}: configuration differs at {diff}")
                    else:
                        rep.note(f"{label}: attribute {name}@{k}: NEW's configuration holds OLD's "
                                 f"and adds sections {added}")
                elif m and k in EXEMPT_ATTRS:
                    rep.note(f"{label}: attribute {name}@{k} differs (exempt): {m}")
                elif m:
                    found.append(f"{label}: attribute {name}@{k}: {m}")
    for m in found[:MAX_DETAILS]:
        rep.diff(m)
    if len(found) > MAX_DETAILS:
        rep.diff(f"{label}: ... and {len(found) - MAX_DETAILS} more differences")


def _number(s):
    try:
        return int(s)
    except ValueError:
        pass
    try:
        return float(s)
    except ValueError:
        return s


def _same(x, y):
    """Exact equality of two CSV fields read by _number (NaN equals NaN)."""
    if isinstance(x, str) or isinstance(y, str):
        return isinstance(x, str) and isinstance(y, str) and x == y
    if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
        return True
    return x == y


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def compare_csv(pa, pb, rep, label):
    """Column by column, exactly, except the columns whose header mentions 'wall'."""
    rep.files += 1
    ra, rb = read_csv(pa), read_csv(pb)
    if not ra or not rb:
        if ra != rb:
            rep.diff(f"{label}: empty in {'OLD' if not ra else 'NEW'}")
        return
    ha, hb = ra[0], rb[0]
    if ha != hb:
        rep.diff(f"{label}: header differs: OLD {ha} / NEW {hb}")
    if len(ra) != len(rb):
        rep.diff(f"{label}: {len(ra) - 1} rows in OLD, {len(rb) - 1} in NEW")
    cols = [h for h in ha if h in hb and "wall" not in h.lower()]
    skipped = [h for h in ha if "wall" in h.lower()]
    found = []
    for h in cols:
        ia, ib = ha.index(h), hb.index(h)
        first, count, worst = None, 0, 0.0
        for r, (x, y) in enumerate(zip(ra[1:], rb[1:]), start=1):
            if len(x) <= ia or len(y) <= ib:
                if len(x) != len(y):
                    found.append(f"{label}: row {r} has {len(x)} fields in OLD, {len(y)} in NEW")
                continue
            u, v = _number(x[ia]), _number(y[ib])
            if not _same(u, v):
                count += 1
                if first is None:
                    first = (r, x[0], x[ia], y[ib])
                if isinstance(u, (int, float)) and isinstance(v, (int, float)):
                    d = abs(float(u) - float(v))
                    if math.isfinite(d):
                        worst = max(worst, d)
        if first:
            r, step, u, v = first
            found.append(f"{label}: column {h}: {count} rows differ, first row {r} ({ha[0]} {step}): "
                         f"{u} != {v}; max |diff| {worst:.6g}")
    for m in sorted(set(found), key=found.index)[:MAX_DETAILS]:
        rep.diff(m)
    if len(found) > MAX_DETAILS:
        rep.diff(f"{label}: ... and {len(found) - MAX_DETAILS} more differences")
    return skipped


def compare_keys(pa, pb, rep, label, config_superset_ok=False):
    """'key: value' lines (zoom_level_done), exactly, except the keys that mention 'wall', and
    config_fingerprint (a hash of the level's configuration) when `config_superset_ok`: the
    configurations were checked key by key (used_parameters.yaml)."""
    rep.files += 1
    def read(p):
        with open(p) as f:
            return dict(l.split(":", 1) for l in f.read().splitlines() if ":" in l)
    ka, kb = read(pa), read(pb)
    for k in sorted(set(ka) | set(kb)):
        if "wall" in k.lower():
            continue
        if k not in ka or k not in kb:
            rep.diff(f"{label}: key {k} only in {'OLD' if k in ka else 'NEW'}")
        elif k == "config_fingerprint" and config_superset_ok and ka[k] != kb[k]:
            rep.note(f"{label}: {k} differs: the configuration gained sections (checked key by key)")
        elif not _same(_number(ka[k].strip()), _number(kb[k].strip())):
            rep.diff(f"{label}: {k}: {ka[k].strip()} != {kb[k].strip()}")


def _files(d):
    return sorted(f for f in os.listdir(d) if os.path.isfile(os.path.join(d, f))) \
        if os.path.isdir(d) else []


def _name_sets(da, db, names_a, names_b, rep, label, fail=True):
    for n in sorted(set(names_a) ^ set(names_b)):
        msg = f"{label}: {n} only in {'OLD' if n in names_a else 'NEW'}"
        rep.diff(msg) if fail else rep.note(msg)
    return sorted(set(names_a) & set(names_b))


def compare_output_dir(da, db, rep, label):
    """Everything of one output folder (see the module docstring)."""
    for d, side in ((da, "OLD"), (db, "NEW")):
        if not os.path.isdir(d):
            rep.diff(f"{label}: no output folder in {side} ({d})")
            return
    fa, fb = _files(da), _files(db)
    snaps_a = [f for f in fa if f.startswith("snapshot_") and f.endswith(".hdf5")]
    snaps_b = [f for f in fb if f.startswith("snapshot_") and f.endswith(".hdf5")]
    if not snaps_a and not snaps_b:
        rep.diff(f"{label}: no snapshot_*.hdf5 in either run")
    hdf5_a = [f for f in fa if f.endswith(".hdf5")]
    hdf5_b = [f for f in fb if f.endswith(".hdf5")]
    for f in _name_sets(da, db, hdf5_a, hdf5_b, rep, label):
        compare_h5(os.path.join(da, f), os.path.join(db, f), rep, f"{label}/{f}")
    for csvname in ("timeline.csv", "zoom.csv"):
        ina, inb = csvname in fa, csvname in fb
        if ina and inb:
            compare_csv(os.path.join(da, csvname), os.path.join(db, csvname), rep,
                        f"{label}/{csvname}")
        elif ina or inb:
            rep.diff(f"{label}/{csvname}: only in {'OLD' if ina else 'NEW'}")
    if "timeline.csv" not in fa and "timeline.csv" not in fb:
        rep.diff(f"{label}: no timeline.csv in either run")
    # The configuration actually used: every key OLD recorded, with its value, in NEW (which may
    # add the sections of modules registered since).
    superset_ok = False
    if "used_parameters.yaml" in fa and "used_parameters.yaml" in fb:
        with open(os.path.join(da, "used_parameters.yaml")) as x, \
                open(os.path.join(db, "used_parameters.yaml")) as y:
            diff, added = config_superset(x.read(), y.read())
        if diff:
            rep.diff(f"{label}/used_parameters.yaml: configuration differs at {diff}")
        else:
            superset_ok = True
            if added:
                rep.note(f"{label}/used_parameters.yaml: NEW adds sections {added}")
    # The pipeline's summary of a level: every key but the wall time.
    if "zoom_level_done" in fa or "zoom_level_done" in fb:
        if "zoom_level_done" in fa and "zoom_level_done" in fb:
            compare_keys(os.path.join(da, "zoom_level_done"), os.path.join(db, "zoom_level_done"),
                         rep, f"{label}/zoom_level_done", superset_ok)
        else:
            rep.diff(f"{label}/zoom_level_done: only in {'OLD' if 'zoom_level_done' in fa else 'NEW'}")
    # Other files (generated configurations, ...): notes.
    skip = ("timeline.csv", "zoom.csv", "zoom_level_done", "used_parameters.yaml")
    other = [f for f in fa if not f.endswith(".hdf5") and f not in skip and not f.startswith(".")]
    other_b = [f for f in fb if not f.endswith(".hdf5") and f not in skip and not f.startswith(".")]
    for f in _name_sets(da, db, other, other_b, rep, label, fail=False):
        with open(os.path.join(da, f), "rb") as x, open(os.path.join(db, f), "rb") as y:
            if x.read() != y.read():
                rep.note(f"{label}/{f}: differs (not an output compared bit for bit)")
    # boundary/: every file.
    ba, bb = os.path.join(da, "boundary"), os.path.join(db, "boundary")
    if os.path.isdir(ba) or os.path.isdir(bb):
        for f in _name_sets(ba, bb, _files(ba), _files(bb), rep, f"{label}/boundary"):
            pa, pb = os.path.join(ba, f), os.path.join(bb, f)
            if h5py.is_hdf5(pa) and h5py.is_hdf5(pb):
                compare_h5(pa, pb, rep, f"{label}/boundary/{f}")
            else:
                rep.files += 1
                with open(pa, "rb") as x, open(pb, "rb") as y:
                    if x.read() != y.read():
                        rep.diff(f"{label}/boundary/{f}: bytes differ")
    # checkpoints/: the same names; the newest one's common datasets.
    ca, cb = os.path.join(da, "checkpoints"), os.path.join(db, "checkpoints")
    cka = [f for f in _files(ca) if f.endswith(".hdf5")]
    ckb = [f for f in _files(cb) if f.endswith(".hdf5")]
    if cka != ckb:
        rep.diff(f"{label}/checkpoints: OLD has {cka}, NEW has {ckb}")
    if cka and ckb:
        compare_h5(os.path.join(ca, cka[-1]), os.path.join(cb, ckb[-1]), rep,
                   f"{label}/checkpoints/{cka[-1]}" + ("" if cka[-1] == ckb[-1] else f"|{ckb[-1]}"),
                   checkpoint=True)
    elif cka or ckb:
        rep.diff(f"{label}/checkpoints: none in {'NEW' if cka else 'OLD'}")
    for d, side in ((da, "OLD"), (db, "NEW")):
        extra = [s for s in os.listdir(d) if os.path.isdir(os.path.join(d, s))
                 and s not in ("boundary", "checkpoints", "logs")]
        if extra:
            rep.note(f"{label}: sub-folders not compared in {side}: {extra}")


# ------------------------------------------------------------------------------------------------
# The cases. make_ics(run, ics) runs with OLD and writes into the ICs folder; run(s) makes the
# configurations and runs one binary in s.root; `outputs` are the output folders (relative to the
# case's run folder) to compare.

UNITS_MPC = {"length_in_cm": 3.0856775814913673e24 / 0.7, "mass_in_g": 1.98841e43 / 0.7,
             "velocity_in_cm_per_s": 1.0e5}
DT_10MYR = 10.0e-3 / (3.0856775814913673e19 / 0.7 / 3.15576e16)  # 10 Myr in (Mpc/h) / (km/s)


class Case:
    name = ""
    title = ""
    outputs = ["out"]

    def make_ics(self, s):
        raise NotImplementedError

    def run(self, s):
        raise NotImplementedError

    def after(self, new_side_factory, work, rep):
        """Extra legs after both runs (NEW only); None by default."""


class PlummerDirect(Case):
    name, title = "plummer_direct", "Plummer sphere N = 1024, direct summation, 1000 steps"
    method, n = "direct", 1024

    def make_ics(self, s):
        s("ic", "plummer", s.config("ic.yaml", {
            "output": {"file": s.path("ics.hdf5")}, "plummer": {"n": self.n, "seed": 7},
            "units": {"G": 1.0}}))

    def config(self, s):
        return {"ics": {"file": os.path.join(s.ics, "ics.hdf5")}, "units": {"G": 1.0},
                "time": {"begin": 0.0, "end": 2.0, "dt": 0.002},
                "output": {"dir": "out", "times": [0.0, 1.0, 2.0]},
                "gravity": {"softening": 0.02, "method": self.method},
                "checkpoint": {"every_steps": 250}}

    def run(self, s):
        s("run", s.config("run.yaml", self.config(s)))


class PlummerTree(PlummerDirect):
    name, title = "plummer_tree", "Plummer sphere N = 2048, tree (theta 0.8, quadrupoles), 1000 steps"
    method, n = "tree", 2048


class Restart(Case):
    name = "restart"
    title = ("tree Plummer N = 512, 250 steps, checkpoints every 25; NEW also stopped at t = 0.6 "
             "and restarted from its step-100 checkpoint")
    MID, STOP = 100, 150

    def make_ics(self, s):
        s("ic", "plummer", s.config("ic.yaml", {
            "output": {"file": s.path("ics.hdf5")}, "plummer": {"n": 512, "seed": 11},
            "units": {"G": 1.0}}))

    def config(self, s, end):
        return {"ics": {"file": os.path.join(s.ics, "ics.hdf5")}, "units": {"G": 1.0},
                "time": {"begin": 0.0, "end": end, "dt": 0.004},
                "output": {"dir": "out", "times": [0.25, 0.5, 0.75, 1.0]},
                "gravity": {"softening": 0.05, "method": "tree"},
                "checkpoint": {"every_steps": 25, "keep": 100}}

    def run(self, s):
        s("run", s.config("run.yaml", self.config(s, 1.0)))

    def after(self, side, work, rep):
        """NEW: a run stopped at t = 0.6 (step 150), restarted from its checkpoint at step 100 with
        only `--restart CKPT --set time.end=1.0`, against NEW's unbroken run."""
        s = side("NEW restart", "new_restart")
        s("run", s.config("run.yaml", self.config(s, self.STOP * 0.004)))
        out = s.path("out")
        ck = os.path.join(out, "checkpoints", f"checkpoint_{self.MID:010d}.hdf5")
        if not os.path.isfile(ck):
            raise CaseError(f"NEW restart: no checkpoint {ck}")
        with h5py.File(ck, "r") as f:
            t_mid = float(f["State"].attrs["Time"])
        first_leg = read_csv(os.path.join(out, "timeline.csv"))
        # Remove what the restart must write again, so that none of it survives from the first leg.
        for f in _files(out):
            if f.startswith("snapshot_"):
                with h5py.File(os.path.join(out, f), "r") as g:
                    if float(g["Header"].attrs["Time"]) > t_mid:
                        os.remove(os.path.join(out, f))
        for f in _files(os.path.join(out, "checkpoints")):
            if f.startswith("checkpoint_") and int(f[11:21]) > self.MID:
                os.remove(os.path.join(out, "checkpoints", f))
        text, _ = s("run", "--restart", ck, "--set", "time.end=1.0")
        if "restart" not in text.lower():
            rep.note("restart: the restarted run does not say 'restart' on its output")
        # The rows up to the checkpoint's step are carried over verbatim (wall_s included): a
        # binary that ignored --restart and ran from t = 0 would pass the comparison otherwise.
        again = read_csv(os.path.join(out, "timeline.csv"))
        kept = [r for r in first_leg[1:] if int(r[0]) <= self.MID]
        if again[1:len(kept) + 1] != kept:
            rep.diff(f"restart: timeline rows up to step {self.MID} not carried over verbatim "
                     f"(wall_s included) from the first leg: did it restart?")
        return [(f"out (NEW unbroken vs NEW restarted at step {self.MID})",
                 os.path.join(work, "new", "out"), os.path.join(work, "new_restart", "out"))]


class Evrard(Case):
    name, title = "evrard", "Evrard collapse, ~1000 gas particles, tree gravity + SPH, 150 steps"

    def make_ics(self, s):
        s("ic", "evrard", s.config("ic.yaml", {
            "output": {"file": s.path("ics.hdf5")}, "units": {"G": 1.0},
            "evrard": {"n": 1000, "mass": 1.0, "radius": 1.0, "u": 0.05}}))

    def run(self, s):
        s("run", s.config("run.yaml", {
            "ics": {"file": os.path.join(s.ics, "ics.hdf5")}, "units": {"G": 1.0},
            "time": {"begin": 0.0, "end": 0.6, "dt": 0.004},
            "output": {"dir": "out", "times": [0.0, 0.3, 0.6]},
            "gravity": {"enabled": True, "method": "tree", "opening_angle": 0.8,
                        "quadrupole": True, "softening": 0.01},
            "hydro": {"gamma": 5.0 / 3.0, "neighbours": 25, "alpha": 1.0, "beta": 2.0,
                      "energy_equation": "asymmetric"},
            "checkpoint": {"every_steps": 50}}))


class Sod(Case):
    name, title = "sod", "Sod tube, spacing 1/64, box 1 x 1/4 x 1/4 (9216 gas), 100 neighbours, 30 steps"

    def make_ics(self, s):
        s("ic", "sod", s.config("ic.yaml", {
            "output": {"file": s.path("ics.hdf5")},
            "sod": {"gamma": 5.0 / 3.0, "box": [1.0, 0.25, 0.25], "spacing": 0.015625}}))

    def run(self, s):
        s("run", s.config("run.yaml", {
            "ics": {"file": os.path.join(s.ics, "ics.hdf5")}, "box": {"periodic": True},
            "time": {"begin": 0.0, "end": 0.06, "dt": 0.002},
            "output": {"dir": "out", "times": [0.0, 0.03, 0.06]},
            "gravity": {"enabled": False},
            "hydro": {"gamma": 5.0 / 3.0, "neighbours": 100, "alpha": 1.0, "beta": 2.0},
            "checkpoint": {"every_steps": 10}}))


class Courant(Case):
    name = "courant"
    title = "Sedov blast 16^3 lattice, 32 neighbours, adaptive steps (courant 0.2, dt <= 0.01)"
    DT_MAX = 0.01

    def make_ics(self, s):
        s("ic", "sedov", s.config("ic.yaml", {
            "output": {"file": s.path("ics.hdf5")},
            "sedov": {"n": 16, "size": 1.0, "density": 1.0, "energy": 1.0, "heated": 32,
                      "u_background": 1e-6}}))

    def run(self, s):
        s("run", s.config("run.yaml", {
            "ics": {"file": os.path.join(s.ics, "ics.hdf5")}, "box": {"periodic": True},
            "time": {"begin": 0.0, "end": 0.05, "dt": self.DT_MAX, "courant": 0.2},
            "output": {"dir": "out", "times": [0.01, 0.025, 0.05]},
            "gravity": {"enabled": False},
            "hydro": {"gamma": 5.0 / 3.0, "neighbours": 32, "alpha": 1.0, "beta": 2.0},
            "checkpoint": {"every_steps": 10}}))

    def after(self, side, work, rep):
        """A check of the case itself: the Courant limit, not time.dt, sets the steps."""
        tl = read_csv(os.path.join(work, "old", "out", "timeline.csv"))
        dts = [float(r[tl[0].index("dt")]) for r in tl[2:]]
        limited = sum(d < 0.5 * self.DT_MAX for d in dts)
        rep.note(f"courant: {len(dts)} steps of {min(dts):.3g} to {max(dts):.3g}, "
                 f"{limited} shorter than time.dt / 2")
        if limited < len(dts) // 2:
            rep.diff("courant: the Courant limit does not set the steps (case set-up)")
        return []


class IdentityZoom(Case):
    name = "identity_zoom"
    title = ("perpendicular pancake 16^3 lattice, gravity only: parent recording [0.25, 0.75)^3, "
             "child replaying it (refine 1), 30 steps each")
    outputs = ["parent", "child"]

    def make_ics(self, s):
        s("ic", "pancake", s.config("ic.yaml", {
            "pancake": {"case": "perpendicular", "lattice": 16},
            "output": {"file": s.path("ics.hdf5")}}))

    def config(self, s, name, extra):
        cfg = {"ics": {"file": os.path.join(s.ics, "ics.hdf5")}, "box": {"periodic": True},
               "gravity": {"softening": 0.05}, "hydro": {"enabled": False},
               "time": {"begin": 0.0, "end": 0.6, "dt": 0.02},
               "output": {"dir": name, "times": [0.0, 0.3, 0.6]},
               "checkpoint": {"every_steps": 10}}
        cfg.update(extra)
        return s.config(name + ".yaml", cfg)

    def run(self, s):
        s("run", self.config(s, "parent", {"record": {"center": [0.5, 0.5, 0.5], "size": 0.5}}))
        s("run", self.config(s, "child", {"replay": {"dir": s.path("parent", "boundary"),
                                                     "refine": 1}}))


class Comoving(Case):
    name = "comoving"
    title = ("Zel'dovich ICs 8^3 dark matter + 8^3 gas, 20 Mpc/h, comoving tree + Ewald + SPH, "
             "z = 45 to 10 in 10 Myr steps")

    def make_ics(self, s):
        s("ic", "cosmo", s.config("ic.yaml", {
            "output": {"file": s.path("ics.hdf5")},
            "cosmo_ics": {"n": 8, "box": 20.0, "gas": True, "seed": 5},
            "cosmology": {"z_begin": 45}}))

    def run(self, s):
        s("run", s.config("run.yaml", {
            "ics": {"file": os.path.join(s.ics, "ics.hdf5")}, "box": {"periodic": True},
            "units": UNITS_MPC,
            "cosmology": {"enabled": True, "z_begin": 45, "z_end": 10},
            "time": {"dt": DT_10MYR}, "output": {"dir": "out", "redshifts": [45, 20, 10]},
            "gravity": {"softening": 0.1}, "hydro": {"enabled": True, "neighbours": 25},
            "checkpoint": {"every_steps": 20}}))


class PancakeZoom(Case):
    name = "pancake_zoom"
    title = ("examples/pancake at PANCAKE_RES=small: `multizoom zoom` of the 12^3-glass tilted "
             "pancake recording a sub-box of side 0.5, the zoom from the 24^3-glass ICs, to t = 0.76")
    outputs = ["lowres", "zoom"]

    def make_ics(self, s):
        for n in (12, 24):
            s("ic", "glass", s.config(f"glass_{n}.yaml", {
                "output": {"file": s.path(f"glass_{n}.hdf5")},
                "glass": {"n_side": n, "species": "gas"}}))
            s("ic", "pancake", s.config(f"ic_{n}.yaml", {
                "output": {"file": s.path(f"ics_{n}.hdf5")},
                "pancake": {"case": "tilted", "glass": s.path(f"glass_{n}.hdf5"),
                            "amplitude": 0.025}}))

    def run(self, s):
        s.config("lowres.yaml", {
            "ics": {"file": os.path.join(s.ics, "ics_12.hdf5")},
            "box": {"size": 1.0, "periodic": True}, "units": {"G": 1.0},
            "time": {"begin": 0.0, "end": 0.76, "dt": 0.01},
            "output": {"dir": "lowres", "times": [0.76]},
            "gravity": {"softening": 0.02}, "hydro": {"enabled": True, "neighbours": 25},
            "checkpoint": {"every_steps": 50}})
        s.config("zoom.yaml", {
            "output": {"dir": "zoom"}, "hydro": {"enabled": True, "neighbours": 25},
            "checkpoint": {"every_steps": 100}})
        with open(s.path("pipeline.yaml"), "w") as f:
            f.write("levels:\n"
                    "  - config: lowres.yaml\n"
                    "  - config: zoom.yaml\n"
                    "    region: {center: [0.6, 0.6, 0.5], size: 0.5}\n"
                    "    refine: 8\n"
                    f"    ics: {os.path.join(s.ics, 'ics_24.hdf5')}\n")
        s("zoom", s.path("pipeline.yaml"))


class ZoomFromParent(Case):
    name = "zoom_from_parent"
    title = ("2-level `multizoom zoom` (tests/integration/test_zoom_pipeline.py): tilted pancake on "
             "a 12^3 lattice, gas + gravity, level 2 ics: from_parent, refine 8, to t = 0.4")
    outputs = ["level1", "level2"]

    def make_ics(self, s):
        s("ic", "pancake", s.config("ic.yaml", {
            "output": {"file": s.path("ics.hdf5")},
            "pancake": {"case": "tilted", "lattice": 12}}))

    def run(self, s):
        common = {"box": {"periodic": True}, "units": {"G": 1.0}, "hydro": {"enabled": True}}
        s.config("level1.yaml", {
            "ics": {"file": os.path.join(s.ics, "ics.hdf5")}, **common,
            "time": {"begin": 0.0, "end": 0.4, "dt": 0.02},
            "output": {"dir": "level1", "times": [0.4]},
            "gravity": {"softening": 0.02}, "checkpoint": {"every_steps": 100}})
        s.config("level2.yaml", {
            **common, "output": {"dir": "level2", "times": [0.2, 0.4]},
            "checkpoint": {"every_steps": 4}})
        with open(s.path("pipe.yaml"), "w") as f:
            f.write("levels:\n  - {config: level1.yaml}\n"
                    "  - {config: level2.yaml, region: {center: [0.6, 0.6, 0.5], size: 0.5}, "
                    "refine: 8, ics: from_parent}\n")
        s("zoom", s.path("pipe.yaml"))


CASES = [PlummerDirect(), PlummerTree(), Restart(), Evrard(), Sod(), Courant(), IdentityZoom(),
         Comoving(), PancakeZoom(), ZoomFromParent()]


# ------------------------------------------------------------------------------------------------

def run_case(case, old, new, work, keep):
    """Returns (report, seconds dict, folder)."""
    top = os.path.join(work, case.name)
    shutil.rmtree(top, ignore_errors=True)
    os.makedirs(top)
    rep = Report()
    secs = {}
    ics = os.path.join(top, "ics")

    def side(label, exe, final):
        live = os.path.join(top, "run")
        shutil.rmtree(live, ignore_errors=True)
        os.makedirs(live)
        return Side(label, exe, live, ics), live, os.path.join(top, final)

    t0 = time.monotonic()
    try:
        os.makedirs(ics)
        case.make_ics(Side("OLD ic", old, ics, ics))
        secs["ics"] = time.monotonic() - t0
        for label, exe, final in (("OLD", old, "old"), ("NEW", new, "new")):
            t1 = time.monotonic()
            s, live, dest = side(label, exe, final)
            case.run(s)
            os.rename(live, dest)
            secs[final] = time.monotonic() - t1
            print(f"  {label}: {secs[final]:.1f} s", flush=True)
        pairs = [(d, os.path.join(top, "old", d), os.path.join(top, "new", d))
                 for d in case.outputs]
        made = []

        def factory(label, final):
            s, live, dest = side(label, new, final)
            made.append((live, dest))
            return s

        t1 = time.monotonic()
        extra = case.after(factory, top, rep) or []
        for live, dest in made:
            os.rename(live, dest)
        if made:
            secs["new_restart"] = time.monotonic() - t1
        for label, da, db in pairs + extra:
            compare_output_dir(da, db, rep, label)
    except CaseError as e:
        rep.diff(f"ERROR {e}")
        rep.error = True
    except Exception as e:  # e.g. a file NEW did not write in the expected layout
        import traceback
        rep.diff(f"ERROR {type(e).__name__}: {e}\n" + traceback.format_exc())
        rep.error = True
    secs["total"] = time.monotonic() - t0
    if not keep and not rep.diffs:
        shutil.rmtree(top, ignore_errors=True)
    return rep, secs, top


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="See the module docstring (head of the file) for details.")
    p.add_argument("old", metavar="OLD", nargs="?", help="reference multizoom executable")
    p.add_argument("new", metavar="NEW", nargs="?", help="multizoom executable to check")
    p.add_argument("--work", default="/tmp/compare_builds",
                   help="work folder (default /tmp/compare_builds); DIR/CASE is emptied first")
    p.add_argument("--keep", action="store_true", help="keep the work folders of identical cases")
    p.add_argument("--only", nargs="+", metavar="CASE", help="run only these cases")
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    a = p.parse_args()
    if a.list:
        for c in CASES:
            print(f"{c.name:18s} {c.title}")
        return 0
    if not a.old or not a.new:
        p.error("OLD and NEW are required")
    names = [c.name for c in CASES]
    for n in a.only or []:
        if n not in names:
            p.error(f"unknown case {n!r}; cases: {', '.join(names)}")
    cases = [c for c in CASES if not a.only or c.name in a.only]
    old, new = (os.path.abspath(x) for x in (a.old, a.new))
    for x in (old, new):
        if not (os.path.isfile(x) and os.access(x, os.X_OK)):
            p.error(f"{x}: not an executable file")
    work = os.path.abspath(a.work)
    os.makedirs(work, exist_ok=True)
    print(f"OLD {old}\nNEW {new}\nwork {work}; environment "
          f"{' '.join(f'{k}={v}' for k, v in ENV.items())}", flush=True)
    rows, failed = [], False
    t_all = time.monotonic()
    for case in cases:
        print(f"\n== {case.name}: {case.title}", flush=True)
        rep, secs, top = run_case(case, old, new, work, a.keep)
        for n in rep.notes:
            print(f"  note: {n}")
        for d in rep.diffs:
            print(f"  DIFF: {d}")
        if rep.error:
            result = "ERROR (see above)"
        elif rep.diffs:
            first = rep.diffs[0].split(": ", 1)[0]
            result = f"DIFFERS ({len(rep.diffs)} differences, first in {first})"
        else:
            result = "identical"
        failed |= bool(rep.diffs)
        if rep.diffs or a.keep:
            print(f"  kept: {top}")
        t = (f"{secs.get('ics', 0):.1f} + {secs.get('old', 0):.1f} + {secs.get('new', 0):.1f}"
             + (f" + {secs['new_restart']:.1f}" if "new_restart" in secs else ""))
        rows.append((case.name, str(rep.files), result, t))
        print(f"  -> {result} ({rep.files} files compared, {secs['total']:.1f} s)", flush=True)
    head = ("case", "files compared", "result", "seconds (ICs + OLD + NEW [+ restart])")
    w = [max(len(r[i]) for r in rows + [head]) for i in range(4)]
    print()
    for r in [head, tuple("-" * x for x in w)] + rows:
        print(" | ".join(r[i].ljust(w[i]) for i in range(4)).rstrip())
    print(f"\n{'DIFFERENCES FOUND' if failed else 'all cases identical'} "
          f"({time.monotonic() - t_all:.0f} s)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
