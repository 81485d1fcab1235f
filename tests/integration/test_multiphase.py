#!/usr/bin/env python3
"""The multiphase physics (issue 16): cooling, the warm/cold phases and sticky collisions of cold
gas, end to end, plus the refusal of bad input to them.

The box: a periodic box of 5 kpc (units kpc, 1e10 Msun, km/s; time unit 0.978 Gyr), gravity off,
SPH on (32 neighbours), cooling (wss09) and sticky collisions (radius 0.3 kpc, beta_r = beta_t =
0.7) on, fixed steps dt = 1e-3 (0.98 Myr), 100 of them. Warm gas: a 6^3 lattice at n_H = 0.1
cm^-3, 1e6 K (fully ionised mu = 4 / (3 + 5 X)), Z = 0.1 solar, random velocities of 10 km/s per
axis (Mach 0.07). Cold gas: 125 particles of the same mass at random places, Phase 1, 5000 K
(neutral mu = 4 / (1 + 3 X)), Z = 0, 50 km/s per axis, so that they collide from the start and
E_sticky becomes a sizeable share of the energy. phases.cold_temperature_K is 1.2e4 rather than
1e4: the cooling rate falls steeply below ~1.5e4 K, so gas that reaches 1.2e4 K within 6 steps
would linger above 1e4 K for tens of Myr; with 1.2e4 the whole lattice turns cold at step 6 and
the remaining 94 steps are pure cold-phase dynamics (collisions only), checked exactly below.
Whole script: ~2.5 s on two cores (18 short runs).

A. Bad input exits with status 2 and stderr naming the key or dataset: cooling.model: kwh69
   (names cooling.model and suggests kwh96); cooling.hydrogen_fraction 0 and 1.5; sticky.beta_r
   1.5; sticky.radius 0; reionization.heating_erg_per_g_s -1; reionization in a non-comoving run
   (names reionization and cosmology); reionization.z_end 16 above z_start 15 in a comoving run;
   cooling with idealised units (units.G only; names cooling); reionization without
   phases.enabled (names both keys); ICs with a PartType0/Phase of 2
   (names Phase) and with a Metallicity of -0.1 (names Metallicity). A control run of the same
   box must succeed, so that the checks are not passed by a program that refuses everything.
B. The energy budget B = E_total + E_radiated + E_sticky - E_reion - E_feedback stays at B(0) to
   1e-4 relative at every timeline row (measured: 2.55e-5, at step 3). Cooling and collisions
   book exactly what they take from u or v, so what remains is the time-integration error of
   the warm phase's SPH with fixed steps: the same box with cooling off (adiabatic SPH, nothing
   turns cold) drifts by 3.8e-5 at this dt and 8.0e-6 at dt / 2. A term missing from the budget
   is far larger: E_radiated ends at 0.90 of |B(0)|, E_sticky at 7.7e-2. Convergence: the same run
   at dt / 2 (200 steps) must drift by less than 1/3 of it (second order: 1/4; measured 4.09e-6,
   ratio 6.2); a booking error of first order in dt (u or v taken at the wrong point of the step)
   would give 1/2, one that does not depend on dt 1. All cold: from the second row on which
   M_warm is 0 (the step in which the last warm particle turns cold still ends with its SPH half
   kick) no SPH force acts and cold gas does not cool, so B is constant to 1e-12 of |B(0)|
   (round-off; measured 1.2e-16 while 556 collisions dissipate 6.7e-2 of |B(0)|: each collision's
   E_sticky must equal the kinetic energy it removes to ~1e-11). The gas must be all cold by step
   20 and stay so. Momentum: |p - p0| <= 1e-12 sum m|v| at every row (SPH and the collisions both
   conserve it pairwise; measured 5e-17). Mass: M_warm + M_cold + M_star equals the sum of the IC
   masses to 1e-12 relative at every row (a phase change moves mass between columns; measured
   8e-15). The gas turns cold: M_warm ends below half its initial value and M_cold above its
   initial value; N_collisions and E_sticky end > 0 (else the budget would not test E_sticky).
C. Restart bit for bit: the run stopped at step 5 (still all warm: the phase changes, the SPH of
   the warm gas and the cooling come after the restart) and, separately, at step 50 (the middle,
   all cold), each restarted (--restart DIR --set time.end=0.1), ends with every PartType0 dataset
   of the final snapshot equal (np.array_equal, by ParticleIDs) to the unbroken run's, and every
   timeline field except wall_s equal on every row. No tolerance: the state (phases, metallicities,
   the cooling and sticky totals) must come back exactly.
D. The Temperature dataset. At t = 0 against an independent mean molecular weight: the warm
   particles have T = 2 mu u m_p / (3 k) with the fully ionised mu, to 1e-2 (gas in CIE at 1e6 K
   is ionised to well below 1e-2 in mu; measured 3.6e-4; a neutral mu is off by a factor 2.1), and
   the cold ones with the neutral mu to 1e-2 (H is neutral in CIE at 5000 K; measured 1.4e-4; an
   ionised mu is 2.1x off). At every snapshot (t = 0, 0.005: the last step before the lattice turns
   cold, 0.05, 0.1): Phase is 0 or 1, Phase == 1 exactly where Temperature <= cold_temperature_K
   (every warm particle above it, every cold one at or below), and Density and SmoothingLength are
   positive and finite for every gas particle, cold ones included. The snapshots must hold warm
   gas at t = 0.005 and none at the end, so that both sides of the threshold are tested.
E. Comoving: cold gas keeps its physical energy; reionization heating adds Gamma dt_window
   (comoving_cold's docstring).
"""

import os

import h5py
import numpy as np

import common as c

KPC, MSUN, KMS = 3.085678e21, 1.98847e33, 1.0e5
K_B, M_P, X = 1.380649e-16, 1.67262192369e-24, 0.76
UNITS = {"length_in_cm": 3.085678e21, "mass_in_g": 1.98847e43, "velocity_in_cm_per_s": 1.0e5}
MU_IONISED = 4.0 / (3.0 + 5.0 * X)
MU_NEUTRAL = 4.0 / (1.0 + 3.0 * X)
BOX = 5.0
N_SIDE = 6          # warm lattice
N_COLD = 125        # cold particles
T_WARM, T_COLD, T_THRESHOLD = 1.0e6, 5.0e3, 1.2e4
N_H = 0.1           # cm^-3
Z_WARM = 0.1 * 0.0129
DT, STEPS = 1.0e-3, 100
T_END = DT * STEPS
BUDGET_TOL = 1e-4
SNAPS = (0.0, 5 * DT, T_END / 2, T_END)  # snapshot_0001: the last step before any warm gas is cold
THREADS = "2"


def u_of_T(T, mu):
    return 1.5 * K_B * T / (mu * M_P) / KMS**2


def T_of_u(u, mu):
    return 2.0 * mu * M_P * u * KMS**2 / (3.0 * K_B)


def write_ics(path, pos, vel, mass, u, phase=None, metallicity=None, box=BOX):
    return c.write_gas_ics(path, pos, vel, mass, u, box, phase, metallicity)


def box_particles():
    """(pos, vel, mass, u, phase, metallicity) of the box: the warm lattice then the cold cloud."""
    rng = np.random.default_rng(11)
    g = (np.arange(N_SIDE) + 0.5) * BOX / N_SIDE
    warm = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    nw = len(warm)
    rho = N_H * M_P / X / (1e10 * MSUN / KPC**3)
    m = rho * BOX**3 / nw
    cold = rng.uniform(0.0, BOX, (N_COLD, 3))
    pos = np.concatenate([warm, cold])
    vw = rng.normal(0.0, 10.0, (nw, 3))
    vc = rng.normal(0.0, 50.0, (N_COLD, 3))
    vel = np.concatenate([vw - vw.mean(axis=0), vc - vc.mean(axis=0)])
    n = nw + N_COLD
    mass = np.full(n, m)
    u = np.concatenate([np.full(nw, u_of_T(T_WARM, MU_IONISED)),
                        np.full(N_COLD, u_of_T(T_COLD, MU_NEUTRAL))])
    phase = np.concatenate([np.zeros(nw), np.ones(N_COLD)]).astype(np.uint8)
    z = np.concatenate([np.full(nw, Z_WARM), np.zeros(N_COLD)])
    return pos, vel, mass, u, phase, z


def physics_config(ics, out, **over):
    cfg = {"ics": {"file": ics}, "box": {"periodic": True}, "units": dict(UNITS),
           "gravity": {"enabled": False}, "hydro": {"neighbours": 32},
           "time": {"begin": 0.0, "end": T_END, "dt": DT},
           "output": {"dir": out, "times": list(SNAPS)},
           "cooling": {"enabled": True, "model": "wss09", "hydrogen_fraction": X},
           "phases": {"enabled": True, "cold_temperature_K": T_THRESHOLD},
           "sticky": {"enabled": True, "radius": 0.3, "beta_r": 0.7, "beta_t": 0.7},
           "checkpoint": {"every_steps": 0}}
    for k, v in over.items():
        if v is None:
            cfg.pop(k, None)
        else:
            cfg[k] = v
    return cfg


def budget(tl):
    return tl["E_total"] + tl["E_radiated"] + tl["E_sticky"] - tl["E_reion"] - tl["E_feedback"]


def budget_drift(tl):
    """(largest |B - B0| / |B0| over the rows, its row index, |B0|)."""
    B = budget(tl)
    drift = np.abs(B - B[0]) / abs(B[0])
    k = int(np.argmax(drift))
    return drift[k], k, abs(B[0])


def energy_budget(exe, d, ics, mass):
    cfg = c.write_config(f"{d}/run.yaml", physics_config(ics, "out"))
    r = c.run_ok([exe, "run", cfg, "--threads", THREADS])
    c.check(not c.crash_markers(r.err), "crash markers on stderr:\n" + r.describe())
    header, _, tl = c.read_timeline(f"{d}/out/timeline.csv")
    for col in ("E_radiated", "E_sticky", "N_collisions", "M_warm", "M_cold", "M_star", "E_reion",
                "E_feedback"):
        c.check(col in header, f"timeline.csv lacks {col}: {header}")
    c.check(int(tl["step"][-1]) == STEPS, f"the run ended at step {tl['step'][-1]}, not {STEPS}")
    drift, k, E0 = budget_drift(tl)
    print(f"budget: largest |B - B0| / |B0| = {drift:.2e} (step {int(tl['step'][k])}); "
          f"E_radiated {tl['E_radiated'][-1] / E0:.3f}, E_sticky {tl['E_sticky'][-1] / E0:.2e} "
          f"of |B0|, N_collisions {int(tl['N_collisions'][-1])}, E_clamp {tl['E_clamp'][-1]:.2e}")
    c.check(drift < BUDGET_TOL,
            f"energy budget drifts by {drift:.2e} (step {int(tl['step'][k])}) > {BUDGET_TOL}")
    c.check(tl["N_collisions"][-1] > 0 and tl["E_sticky"][-1] > 0,
            "no sticky collisions: the budget check does not test E_sticky")
    # The same run at dt / 2 (200 steps): an integration error falls by ~4, a booking error not.
    half_dt = physics_config(ics, "half_dt")
    half_dt["time"]["dt"] = DT / 2
    half_dt["output"]["times"] = [T_END]
    c.run_ok([exe, "run", c.write_config(f"{d}/half_dt.yaml", half_dt), "--threads", THREADS])
    _, _, tl2 = c.read_timeline(f"{d}/half_dt/timeline.csv")
    drift2 = budget_drift(tl2)[0]
    print(f"budget at dt / 2: {drift2:.2e} (ratio {drift / drift2:.1f})")
    c.check(drift2 < drift / 3, f"the budget drift does not converge: {drift:.2e} at dt, "
            f"{drift2:.2e} at dt / 2 (second order: ratio 4)")
    # All cold: from the second row with M_warm = 0 (the step in which the last warm particle
    # turns cold still ends with its SPH half kick) only collisions act.
    cold = np.nonzero(tl["M_warm"] == 0)[0]
    c.check(len(cold) > 1 and cold[0] <= 20 and np.all(np.diff(cold) == 1),
            f"the warm gas is not all cold from step 20 on (M_warm = 0 at rows {cold})")
    B = budget(tl)[cold[1]:]
    late = np.abs(B - B[0]).max() / E0
    dst = (tl["E_sticky"][-1] - tl["E_sticky"][cold[1]]) / E0
    ncoll = int(tl["N_collisions"][-1] - tl["N_collisions"][cold[1]])
    print(f"all cold from step {int(tl['step'][cold[0]])}: budget constant to {late:.2e} of |B0| "
          f"while {ncoll} collisions dissipate {dst:.2e} of |B0|")
    c.check(ncoll > 0, "no collisions once the gas is all cold")
    c.check(late < 1e-12, f"the all-cold budget changes by {late:.2e} of |B0| (> 1e-12)")
    p = np.stack([tl["p_x"], tl["p_y"], tl["p_z"]], axis=1)
    dp = np.abs(p - p[0]).max() / tl["sum_m_abs_v"].max()
    print(f"momentum: max |p - p0| / sum m|v| = {dp:.2e}")
    c.check(dp < 1e-12, f"momentum changes by {dp:.2e} of sum m|v|")
    M = mass.sum()
    dm = np.abs(tl["M_warm"] + tl["M_cold"] + tl["M_star"] - M).max() / M
    print(f"mass: max |M_warm + M_cold + M_star - M| / M = {dm:.2e}; "
          f"M_warm {tl['M_warm'][0] / M:.3f} -> {tl['M_warm'][-1] / M:.3f}, "
          f"M_cold {tl['M_cold'][0] / M:.3f} -> {tl['M_cold'][-1] / M:.3f} of M")
    c.check(dm < 1e-12, f"M_warm + M_cold + M_star differs from the IC mass by {dm:.2e}")
    c.check(tl["M_warm"][-1] < 0.5 * tl["M_warm"][0] and tl["M_cold"][-1] > tl["M_cold"][0],
            "the warm gas did not turn cold")
    return f"{d}/out"


def restart(exe, d, ics, ref):
    last = f"snapshot_{len(SNAPS) - 1:04d}.hdf5"
    a = c.read_particles(f"{ref}/{last}", 0)
    h1, r1, _ = c.read_timeline(f"{ref}/timeline.csv")
    keep = [i for i, h in enumerate(h1) if h != "wall_s"]
    for name, stop in (("early", 5 * DT), ("half", T_END / 2)):
        cfg = physics_config(ics, name)
        cfg["time"]["end"] = stop
        path = c.write_config(f"{d}/{name}.yaml", cfg)
        c.run_ok([exe, "run", path, "--threads", THREADS])
        c.run_ok([exe, "run", path, "--threads", THREADS, "--restart", f"{d}/{name}", "--set",
                  f"time.end={T_END!r}"])
        b = c.read_particles(f"{d}/{name}/{last}", 0)
        c.check(sorted(a) == sorted(b), f"{name}: datasets {sorted(b)}, unbroken {sorted(a)}")
        for k in sorted(a):
            c.check(a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k]),
                    f"restart at t = {stop}: PartType0/{k} differs from the unbroken run")
        h2, r2, _ = c.read_timeline(f"{d}/{name}/timeline.csv")
        c.check(h1 == h2 and len(r1) == len(r2), f"{name}: timeline header or length differs")
        for x, y in zip(r1, r2):
            c.check([x[i] for i in keep] == [y[i] for i in keep],
                    f"restart at t = {stop}: timeline differs at step {x[0]}")
        print(f"restart at t = {stop:g}: {len(a)} PartType0 datasets and the timeline identical")
    print(f"datasets: {', '.join(sorted(a))}")


def temperature(ref, phase0):
    s0 = c.read_particles(f"{ref}/snapshot_0000.hdf5", 0)
    c.check("Temperature" in s0 and "Phase" in s0,
            f"snapshot lacks Temperature or Phase: {sorted(s0)}")
    warm0, cold0 = phase0 == 0, phase0 == 1
    c.check(np.array_equal(s0["Phase"], phase0), "snapshot 0: Phase is not the ICs'")
    Tw = T_of_u(s0["InternalEnergy"][warm0], MU_IONISED)
    Tc = T_of_u(s0["InternalEnergy"][cold0], MU_NEUTRAL)
    ew = np.abs(s0["Temperature"][warm0] / Tw - 1).max()
    ec = np.abs(s0["Temperature"][cold0] / Tc - 1).max()
    print(f"t = 0: Temperature against the ionised mu (warm) {ew:.2e}, neutral mu (cold) {ec:.2e}")
    c.check(ew < 1e-2, f"warm Temperature differs from the fully ionised value by {ew:.2e}")
    c.check(ec < 1e-2, f"cold Temperature differs from the neutral value by {ec:.2e}")
    n_warm = []
    for i, t in enumerate(SNAPS):
        s = c.read_particles(f"{ref}/snapshot_{i:04d}.hdf5", 0)
        T, ph = s["Temperature"], s["Phase"]
        c.check(set(np.unique(ph).tolist()) <= {0, 1}, f"t = {t}: Phase values {np.unique(ph)}")
        bad = np.nonzero((ph == 1) != (T <= T_THRESHOLD))[0]
        warm = ph == 0
        n_warm.append(int(warm.sum()))
        print(f"t = {t:.3f}: {np.sum(~warm)} cold (T <= {T[~warm].max():.4g} K), {warm.sum()} warm"
              + (f" (T >= {T[warm].min():.4g} K)" if warm.any() else ""))
        c.check(len(bad) == 0, f"t = {t}: {len(bad)} particles whose Phase disagrees with "
                f"Temperature <= {T_THRESHOLD}: IDs {s['ParticleIDs'][bad][:5]}, T {T[bad][:5]}, "
                f"Phase {ph[bad][:5]}")
        for k in ("Density", "SmoothingLength"):
            c.check(np.all(np.isfinite(s[k]) & (s[k] > 0)), f"t = {t}: {k} not positive and finite")
    c.check(n_warm[1] > 0 and n_warm[-1] == 0, f"warm particles per snapshot {n_warm}: the "
            f"threshold is not tested on both sides")


def bad_input(exe, d, good):
    pos, vel, mass, u, phase, z = good

    def case(name, expected, ics_over=None, **over):
        cd = os.path.join(d, name.replace(" ", "_"))
        os.makedirs(cd)
        ph, zz = phase, z
        if ics_over:
            ph, zz = ics_over(phase.copy(), z.copy())
        ics = write_ics(f"{cd}/ics.hdf5", pos, vel, mass, u, ph, zz)
        cfg = physics_config(ics, "out", **over)
        if "cosmology" in over:  # times come from the redshifts
            cfg["time"] = {"dt": DT}
            cfg["output"] = {"dir": "out", "redshifts": [10]}
        else:
            cfg["time"] = {"begin": 0.0, "end": 2 * DT, "dt": DT}
            cfg["output"] = {"dir": "out", "times": [2 * DT]}
        r = c.run([exe, "run", c.write_config(f"{cd}/run.yaml", cfg)], quiet=True, cwd=cd)
        ok = (expected is None and r.rc == 0) or (
            expected is not None and r.rc == 2 and all(e in r.err for e in expected))
        c.check(ok and not c.crash_markers(r.err),
                f"{name}: expected {'exit 0' if expected is None else f'exit 2 naming {expected}'}"
                f"\n" + r.describe())
        if expected is not None:
            c.check(not os.path.isdir(f"{cd}/out") or not any(
                e.name.startswith("snapshot_") for e in os.scandir(f"{cd}/out")),
                f"{name}: a snapshot was written")
        print(f"{name}: exit {r.rc}" + (f": {r.err.strip().splitlines()[-1]}" if r.rc else ""))

    cool = {"enabled": True, "model": "wss09", "hydrogen_fraction": X}
    stick = {"enabled": True, "radius": 0.3, "beta_r": 0.7, "beta_t": 0.7}
    reion = {"enabled": True, "z_start": 15, "z_end": 6, "heating_erg_per_g_s": 7.0e-5}
    case("control", None)
    case("misspelt model", ["cooling.model", "kwh69", "kwh96"], cooling=dict(cool, model="kwh69"))
    case("hydrogen fraction 0", ["cooling.hydrogen_fraction"],
         cooling=dict(cool, hydrogen_fraction=0.0))
    case("hydrogen fraction 1.5", ["cooling.hydrogen_fraction"],
         cooling=dict(cool, hydrogen_fraction=1.5))
    case("beta_r 1.5", ["sticky.beta_r"], sticky=dict(stick, beta_r=1.5))
    case("radius 0", ["sticky.radius"], sticky=dict(stick, radius=0.0))
    case("negative heating", ["reionization.heating_erg_per_g_s"],
         reionization=dict(reion, heating_erg_per_g_s=-1.0))
    case("reionization without cosmology", ["reionization", "cosmology"], reionization=reion)
    case("z_end above z_start", ["reionization.z_end"], reionization=dict(reion, z_end=16),
         cosmology={"enabled": True, "z_begin": 20, "z_end": 10})
    case("cooling in idealised units", ["cooling"], units={"G": 1.0})
    case("reionization without phases", ["reionization.enabled", "phases.enabled"],
         reionization=reion, phases=None, cosmology={"enabled": True, "z_begin": 20, "z_end": 10})

    def phase2(ph, zz):
        ph[7] = 2
        return ph, zz

    def negative_z(ph, zz):
        zz[3] = -0.1
        return ph, zz

    case("Phase 2", ["Phase"], ics_over=phase2)
    case("negative metallicity", ["Metallicity"], ics_over=negative_z)


COSMO_UNITS = {"length_in_cm": 4.408110830701953e24, "mass_in_g": 2.8405857142857142e43,
               "velocity_in_cm_per_s": 1.0e5}  # Mpc/h, 1e10 Msun/h, km/s (h = 0.7)
HEAT = 1.0e-5  # erg/g/s: lifts 100 K gas by ~2000 K over the window, far below the threshold


def cosmic_time(z):
    """Seconds since the big bang in flat LCDM (omega_m 0.3, omega_lambda 0.7, h 0.7: the
    defaults), t = 2 / (3 H0 sqrt(OL)) asinh(sqrt(OL / Om) a^1.5)."""
    h0 = 70.0 * 1e5 / 3.0856775814913673e24
    a = 1.0 / (1.0 + z)
    return 2.0 / (3.0 * h0 * np.sqrt(0.7)) * np.arcsinh(np.sqrt(0.7 / 0.3) * a**1.5)


def comoving_cold(exe, d):
    """E. Comoving runs: cold gas keeps its physical energy, and reionization heating adds
    heating_erg_per_g_s times the time spent in the window to it. A 20 Mpc/h box of 8^3 gas
    and 8^3 dark matter (Zel'dovich ICs at z = 20, gas at 100 K: cold from the start), gravity
    off (nothing but the expansion acts), steps of 1 Myr to z = 5. Without heating every cold
    particle's physical InternalEnergy at z = 5 equals its value at z = 20 to 1e-10 (one rescale
    per step of u~ = a^2 u, ~1000 roundings); with 1e-5 erg/g/s from z = 15 to 6 it rises by
    exactly 1e-5 (t(z=6) - t(z=15)) (the analytic LCDM ages, no radiation) to 1e-3 (the window's
    edges are resolved to 1/8 of a step: 2 x 0.125 Myr of its 630 Myr = 4e-4), and the gas stays
    cold (2000 K above 100 K: far from 1e4). A cold phase that cooled with the expansion (u ~
    a^-2) would end 14 times lower. Measured: 4.4e-15 and 8.7e-6."""
    ic = c.write_config(f"{d}/ic.yaml", {
        "output": {"file": f"{d}/ics.hdf5"},
        "cosmo_ics": {"n": 8, "box": 20.0, "temperature": 100.0},
        "cosmology": {"z_begin": 20}})
    r = c.run([exe, "ic", "cosmo", ic], quiet=True, cwd=d)
    c.check(r.rc == 0, "ic cosmo\n" + r.describe())
    results = {}
    for name, heat in (("frozen", None), ("heated", HEAT)):
        cfg = {"ics": {"file": f"{d}/ics.hdf5"}, "box": {"periodic": True}, "units": COSMO_UNITS,
               "cosmology": {"enabled": True, "z_begin": 20, "z_end": 5},
               "time": {"dt": 7.16e-7}, "output": {"dir": name, "redshifts": [5, 20]},
               "gravity": {"enabled": False}, "phases": {"enabled": True},
               "checkpoint": {"every_steps": 0}}
        if heat:
            cfg["reionization"] = {"enabled": True, "z_start": 15, "z_end": 6,
                                   "heating_erg_per_g_s": heat}
        r = c.run([exe, "run", c.write_config(f"{d}/{name}.yaml", cfg), "--threads", THREADS],
                  quiet=True, cwd=d)
        c.check(r.rc == 0, f"{name}\n" + r.describe())
        snaps = []
        for k in (0, 1):
            with h5py.File(f"{d}/{name}/snapshot_{k:04d}.hdf5", "r") as f:
                g = f["PartType0"]
                o = np.argsort(g["ParticleIDs"][:])
                snaps.append((g["InternalEnergy"][:][o], g["Phase"][:][o]))
        (u0, p0), (u1, p1) = snaps
        c.check(np.all(p0 == 1) and np.all(p1 == 1), f"{name}: not all gas cold")
        results[name] = (u0, u1)
    u0, u1 = results["frozen"]
    frozen = np.max(np.abs(u1 / u0 - 1))
    print(f"cold gas without heating: max |u(z=5) / u(z=20) - 1| = {frozen:.2e} (limit 1e-10)")
    c.check(frozen < 1e-10, "cold gas did not keep its physical energy")
    u0, u1 = results["heated"]
    expect = HEAT * (cosmic_time(6.0) - cosmic_time(15.0)) / 1e10  # (km/s)^2
    gain = np.max(np.abs((u1 - u0) / expect - 1))
    print(f"reionization heating: (u(z=5) - u(z=20)) / (Gamma dt_window) - 1 = {gain:.2e} "
          f"(expected gain {expect:.4g} (km/s)^2; limit 1e-3)")
    c.check(gain < 1e-3, "reionization heating differs from Gamma times the window")


def body():
    exe, _, scratch = c.args()
    good = box_particles()
    pos, vel, mass, u, phase, z = good
    ics = write_ics(f"{scratch}/ics.hdf5", pos, vel, mass, u, phase, z)
    dirs = {}
    for name in ("bad_input", "budget", "restart", "comoving"):
        dirs[name] = os.path.join(scratch, name)
        os.makedirs(dirs[name])
    print("--- bad input")
    bad_input(exe, dirs["bad_input"], good)
    print("--- energy budget")
    ref = energy_budget(exe, dirs["budget"], ics, mass)
    print("--- restart")
    restart(exe, dirs["restart"], ics, ref)
    print("--- temperature")
    temperature(ref, phase)
    print("--- comoving cold gas and reionization heating")
    comoving_cold(exe, dirs["comoving"])


if __name__ == "__main__":
    c.main(body)
