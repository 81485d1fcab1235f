#!/usr/bin/env python3
"""The zoom carries the phases (issue 16): inflow and ghosts recorded by a parent carry Phase and
Metallicity; cold inflow enters the child as cold particles; the replay splits it as it does gas.

The box: periodic, 4 kpc (units kpc, 1e10 Msun, km/s; time unit 0.978 Gyr), gravity off, SPH on
(25 neighbours), phases on (cold_temperature_K 1e4), cooling and sticky collisions off, so that
nothing can change phase: every check below is exact. Warm gas: an 8^3 lattice at n_H = 0.1 cm^-3,
1e6 K (fully ionised mu = 4 / (3 + 5 X)), each particle with its own metallicity (uniform in
[0.005, 0.015]). Cold gas: 64 particles of the same mass, Phase 1, 5000 K (neutral mu =
4 / (1 + 3 X)), metallicities uniform in [0.001, 0.004], at random places in the slab x in [0.3,
0.9), y, z in [1.2, 2.8] just upstream of the recorded region [1, 3)^3. Everything moves at
100 km/s along x (the lattice is a uniform translation, a steady state of SPH), so that over
0 < t < 0.01 (9.8 Myr, 1 kpc) two lattice planes and the cold slab flow into the region through its
x = 1 face, and nothing inserted can reach the far face (2 kpc away) before the end. The parent
steps dt = 5e-4 (20 steps, recording at each); the child (the same lattice at 16^3, 8x the mass
resolution; ICs outside the region dropped by the replay) replays with refine 8 at dt = 2.5e-4 to
the same end, snapshots at t = 0, 0.0025, 0.005, 0.0075, 0.01. Whole script: a few seconds.

Checks:
1. The record. The parent's boundary files hold Phase and Metallicity for the inflow and the
   ghosts. Each recorded inflow particle carries exactly the Phase and Metallicity its ID has in
   the parent's ICs (nothing changes either in the parent; its last snapshot is checked equal to
   the ICs), and the inflow holds both cold (> 0) and warm (> 0) particles. The ghosts are warm
   only (cold gas is not SPH, so the recorder never takes it as a ghost), and they carry their
   ICs' metallicity. So that this cannot pass vacuously, the parent's t = 0 snapshot must hold
   cold particles that the ghost criterion (outside the region within ghost_margin = 1 times their
   SmoothingLength) would take if they were warm.
2. The child's phases. Every child particle with a ParentIDs entry (the inflow children; the
   child's own ICs have none) descends from a parent particle that the record lists as inflow.
   At every snapshot each of them has its parent's Metallicity exactly (np.array_equal: the value
   is copied, not computed); each child of a cold parent particle is cold (Phase 1, and
   Temperature at or below the 1e4 K threshold: the module's definition of cold, as in
   test_multiphase) and each child of a warm one warm (Phase 0, Temperature above it); and each
   child of a cold parent has its parent's InternalEnergy exactly: cold gas has no thermal
   evolution (no SPH, no cooling), and all the cold gas has the same u, so a u gradient of the
   cold phase is zero and a split "as gas" (u + grad u . dx) leaves u unchanged; a gradient taken
   from the warm gas around it (u 400 times the cold one) would not (the recorder records zero
   gradients for cold inflow). Both kinds must have arrived:
   the last snapshot holds children of more than half of the 64 cold particles (all 64 cross the
   face by t ~ 0.007) and of more than 16 warm ones (two lattice planes of 16 cross it).
   (Before the fix in recorder.cpp that gives cold inflow zero gradients, the gradients came
   from the warm gas: at t = 0.0025 50 of 152 cold children arrived warm, and only 24 of 512
   kept the parent's u.)
3. The split. In the last snapshot every parent particle with children has the same number of
   them, 8 = refine, for cold and warm alike (no inserted particle can have left by then), and
   the masses of one parent's children sum to its mass to 1e-12 relative (m / 8 is exact in
   binary, so the sum is exact up to one rounding per addition; measured 0); the zoom.csv total
   of inserted mass equals the sum of the recorded inflow's masses to 1e-12 relative (768
   children of 96 parents).
"""

import csv
import os

import h5py
import numpy as np

import common as c

KPC, MSUN, KMS = 3.085678e21, 1.98847e33, 1.0e5
K_B, M_P, X = 1.380649e-16, 1.67262192369e-24, 0.76
UNITS = {"length_in_cm": 3.085678e21, "mass_in_g": 1.98847e43, "velocity_in_cm_per_s": 1.0e5}
MU_IONISED = 4.0 / (3.0 + 5.0 * X)
MU_NEUTRAL = 4.0 / (1.0 + 3.0 * X)
BOX = 4.0
CENTER, SIZE = [2.0, 2.0, 2.0], 2.0
N_SIDE = 8          # parent's warm lattice (the child's: 2 N_SIDE)
N_COLD = 64
T_WARM, T_COLD, T_THRESHOLD = 1.0e6, 5.0e3, 1.0e4
N_H = 0.1           # cm^-3
V_BULK = 100.0      # km/s along x
DT, T_END = 5.0e-4, 1.0e-2
REFINE = 8
SNAPS = [0.0, 0.0025, 0.005, 0.0075, T_END]
THREADS = "2"


def u_of_T(T, mu):
    return 1.5 * K_B * T / (mu * M_P) / KMS**2


def write_ics(path, pos, vel, mass, u, phase=None, metallicity=None, box=BOX):
    return c.write_gas_ics(path, pos, vel, mass, u, box, phase, metallicity)


def particles(n_side, with_cold, seed):
    """(pos, vel, mass, u, phase, metallicity): the warm lattice of n_side^3, then the cold slab."""
    rng = np.random.default_rng(seed)
    g = (np.arange(n_side) + 0.5) * BOX / n_side
    pos = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    nw = len(pos)
    rho = N_H * M_P / X / (1e10 * MSUN / KPC**3)
    m = rho * BOX**3 / nw
    u = np.full(nw, u_of_T(T_WARM, MU_IONISED))
    phase = np.zeros(nw)
    z = rng.uniform(0.005, 0.015, nw)
    if with_cold:
        cold = np.column_stack([rng.uniform(0.3, 0.9, N_COLD), rng.uniform(1.2, 2.8, N_COLD),
                                rng.uniform(1.2, 2.8, N_COLD)])
        pos = np.concatenate([pos, cold])
        u = np.concatenate([u, np.full(N_COLD, u_of_T(T_COLD, MU_NEUTRAL))])
        phase = np.concatenate([phase, np.ones(N_COLD)])
        z = np.concatenate([z, rng.uniform(0.001, 0.004, N_COLD)])
    n = len(pos)
    vel = np.zeros((n, 3))
    vel[:, 0] = V_BULK
    return pos, vel, np.full(n, m), u, phase.astype(np.uint8), z


def config(ics, out, dt, extra):
    cfg = {"ics": {"file": ics}, "box": {"periodic": True}, "units": dict(UNITS),
           "gravity": {"enabled": False}, "hydro": {"neighbours": 25},
           "time": {"begin": 0.0, "end": T_END, "dt": dt},
           "output": {"dir": out, "times": SNAPS},
           "phases": {"enabled": True, "cold_temperature_K": T_THRESHOLD},
           "checkpoint": {"every_steps": 0}}
    cfg.update(extra)
    return cfg


def run(exe, scratch, name, cfg):
    r = c.run_ok([exe, "run", c.write_config(os.path.join(scratch, name + ".yaml"), cfg),
                  "--threads", THREADS], quiet=True)
    c.check(not c.crash_markers(r.err), f"{name}: crash markers on stderr:\n" + r.describe())
    return os.path.join(scratch, name)


def read_record(bdir):
    """{group: {dataset: concatenated array}} of /Inflow and /Ghosts over the boundary files."""
    files = sorted(f for f in os.listdir(bdir) if f.startswith("boundary_") and f.endswith(".hdf5"))
    c.check(files, f"{bdir}: no boundary file")
    out = {"Inflow": {}, "Ghosts": {}}
    for fn in files:
        with h5py.File(os.path.join(bdir, fn), "r") as f:
            for grp, d in out.items():
                for need in ("Phase", "Metallicity", "ParticleIDs", "Masses"):
                    c.check(need in f[grp], f"{fn}: /{grp} lacks {need}: {sorted(f[grp])}")
                for k in ("Phase", "Metallicity", "ParticleIDs", "Masses"):
                    d.setdefault(k, []).append(f[grp][k][...])
    return {g: {k: np.concatenate(v) for k, v in d.items()} for g, d in out.items()}


def body():
    exe, _, scratch = c.args()
    ppos, pvel, pmass, pu, pphase, pz = particles(N_SIDE, True, 3)
    write_ics(os.path.join(scratch, "parent_ics.hdf5"), ppos, pvel, pmass, pu, pphase, pz)
    cpos, cvel, cmass, cu, cphase, cz = particles(2 * N_SIDE, False, 4)
    write_ics(os.path.join(scratch, "child_ics.hdf5"), cpos, cvel, cmass, cu, cphase, cz)
    c.check(abs(cmass[0] * REFINE / pmass[0] - 1) < 1e-12, "child ICs: not 8x the resolution")
    # IDs of the parent's ICs are 1..N: index = ID - 1.
    n_par = len(pmass)

    parent = run(exe, scratch, "parent",
                 config("parent_ics.hdf5", "parent", DT, {"record": {"center": CENTER,
                                                                     "size": SIZE}}))
    child = run(exe, scratch, "child",
                config("child_ics.hdf5", "child", DT / 2,
                       {"replay": {"dir": os.path.join(parent, "boundary"), "refine": REFINE}}))

    print("--- 1. the record")
    last = c.read_particles(os.path.join(parent, f"snapshot_{len(SNAPS) - 1:04d}.hdf5"), 0)
    c.check(len(last["ParticleIDs"]) == n_par and
            np.array_equal(last["ParticleIDs"], np.arange(1, n_par + 1)),
            "parent: the particles at the end are not those of the ICs")
    c.check(np.array_equal(last["Phase"], pphase) and np.array_equal(last["Metallicity"], pz),
            "parent: Phase or Metallicity changed during the run (cooling is off: they may not)")
    rec = read_record(os.path.join(parent, "boundary"))
    inf, gh = rec["Inflow"], rec["Ghosts"]
    idx = inf["ParticleIDs"].astype(np.int64) - 1
    c.check(np.all((idx >= 0) & (idx < n_par)), "inflow IDs outside the parent's")
    c.check(len(np.unique(idx)) == len(idx), "a parent particle recorded twice as inflow")
    n_cold_in, n_warm_in = int(np.sum(inf["Phase"] == 1)), int(np.sum(inf["Phase"] == 0))
    print(f"inflow recorded: {len(idx)} particles, {n_cold_in} cold, {n_warm_in} warm; "
          f"ghosts recorded: {len(gh['Phase'])} over all records, phases {np.unique(gh['Phase'])}")
    c.check(np.array_equal(inf["Phase"], pphase[idx]),
            "recorded inflow Phase differs from the parent's")
    c.check(np.array_equal(inf["Metallicity"], pz[idx]),
            "recorded inflow Metallicity differs from the parent's")
    c.check(n_cold_in > 0 and n_warm_in > 0,
            f"inflow must hold both phases: {n_cold_in} cold, {n_warm_in} warm")
    gidx = gh["ParticleIDs"].astype(np.int64) - 1
    c.check(len(gidx) > 0, "no ghosts recorded")
    c.check(np.all(gh["Phase"] == 0) and np.all(pphase[gidx] == 0),
            f"cold gas recorded as ghosts: {int(np.sum(pphase[gidx] == 1))} of {len(gidx)}")
    c.check(np.array_equal(gh["Metallicity"], pz[gidx]),
            "recorded ghost Metallicity differs from the parent's")
    s0 = c.read_particles(os.path.join(parent, "snapshot_0000.hdf5"), 0)
    lo = np.array(CENTER) - SIZE / 2
    d = np.maximum(0.0, np.abs(s0["Coordinates"] - np.array(CENTER)) - SIZE / 2)
    outside = np.any((s0["Coordinates"] < lo) | (s0["Coordinates"] >= lo + SIZE), axis=1)
    would = (s0["Phase"] == 1) & outside & (np.linalg.norm(d, axis=1) < s0["SmoothingLength"])
    print(f"t = 0: {int(would.sum())} cold particles within their H of the region "
          f"(ghosts if they were warm)")
    c.check(would.sum() > 0, "no cold gas near the region: the ghost check cannot fail")

    print("--- 2. the child's phases")
    for k, t in enumerate(SNAPS):
        s = c.read_particles(os.path.join(child, f"snapshot_{k:04d}.hdf5"), 0)
        if "ParentIDs" not in s:
            c.check(k == 0, f"t = {t}: no ParentIDs in the child's snapshot (no inflow arrived)")
            print(f"t = {t}: no inflow yet")
            continue
        kids = s["ParentIDs"] > 0
        par = s["ParentIDs"][kids].astype(np.int64)
        c.check(np.all(np.isin(par - 1, idx)), f"t = {t}: ParentIDs that are not recorded inflow")
        ph, T, Z = s["Phase"][kids], s["Temperature"][kids], s["Metallicity"][kids]
        u = s["InternalEnergy"][kids]
        pcold = pphase[par - 1] == 1
        c.check(np.array_equal(Z, pz[par - 1]),
                f"t = {t}: children's Metallicity differs from their parents' "
                f"({int(np.sum(Z != pz[par - 1]))} of {len(Z)})")
        bad_c = pcold & ((ph != 1) | ~(T <= T_THRESHOLD))
        bad_w = ~pcold & ((ph != 0) | ~(T > T_THRESHOLD))
        print(f"t = {t}: {int(pcold.sum())} children of cold parents (Phase {np.unique(ph[pcold])},"
              f" T {T[pcold].min() if pcold.any() else 0:.4g} .. "
              f"{T[pcold].max() if pcold.any() else 0:.4g} K), {int((~pcold).sum())} of warm "
              f"(Phase {np.unique(ph[~pcold])})")
        c.check(not bad_c.any(), f"t = {t}: {int(bad_c.sum())} of {int(pcold.sum())} children of "
                f"cold parents are not cold: parents {np.unique(par[bad_c])[:8]}, Phase "
                f"{ph[bad_c][:8]}, T {T[bad_c][:8]} K (parent T {T_COLD} K)")
        c.check(not bad_w.any(), f"t = {t}: {int(bad_w.sum())} children of warm parents are not "
                f"warm: Phase {ph[bad_w][:8]}, T {T[bad_w][:8]}")
        du = np.abs(u[pcold] / pu[par[pcold] - 1] - 1)
        c.check(np.all(du == 0), f"t = {t}: {int(np.sum(du > 0))} of {int(pcold.sum())} children "
                f"of cold parents do not have their parent's InternalEnergy (largest relative "
                f"difference {du.max() if du.size else 0:.3g})")

    print("--- 3. the split")
    s = c.read_particles(os.path.join(child, f"snapshot_{len(SNAPS) - 1:04d}.hdf5"), 0)
    kids = s["ParentIDs"] > 0
    par = s["ParentIDs"][kids].astype(np.int64)
    m = s["Masses"][kids]
    ids, inv, counts = np.unique(par, return_inverse=True, return_counts=True)
    msum = np.bincount(inv, weights=m)
    pc = pphase[ids - 1] == 1
    n_cold_par, n_warm_par = int(pc.sum()), int((~pc).sum())
    print(f"last snapshot: children of {n_cold_par} cold parents (per parent "
          f"{np.unique(counts[pc])}), of {n_warm_par} warm ({np.unique(counts[~pc])})")
    c.check(n_cold_par > N_COLD // 2, f"only {n_cold_par} of {N_COLD} cold particles arrived")
    c.check(n_warm_par > 16, f"only {n_warm_par} warm parent particles arrived")
    c.check(np.all(counts == REFINE),
            f"children per parent: cold {np.unique(counts[pc])}, warm {np.unique(counts[~pc])} "
            f"(expected {REFINE} for both)")
    rel = np.abs(msum / pmass[ids - 1] - 1)
    print(f"children's mass / parent's mass - 1: cold max {rel[pc].max():.1e}, "
          f"warm max {rel[~pc].max():.1e}")
    c.check(rel.max() < 1e-12, f"children's masses do not sum to the parent's: {rel.max():.2e}")
    with open(os.path.join(child, "zoom.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    m_in = float(rows[-1]["in_mass_total"])
    m_rec = float(inf["Masses"][np.isin(idx + 1, ids)].sum())
    m_all = float(inf["Masses"].sum())
    print(f"zoom.csv: inserted mass {m_in:.6g}, recorded inflow {m_all:.6g} "
          f"(of the parents present at the end {m_rec:.6g})")
    c.check(abs(m_in / m_all - 1) < 1e-12, f"inserted mass {m_in} != recorded inflow {m_all}")


if __name__ == "__main__":
    c.main(body)
