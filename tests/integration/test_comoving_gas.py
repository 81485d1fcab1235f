#!/usr/bin/env python3
"""Comoving SPH: gas in an expanding background, against exact solutions.

Idealised units (G = 1, H0 = `cosmology.hubble0` = 1), unit periodic box, 25 neighbours, fixed
steps of cosmic time; snapshot velocities u = p / a^1.5 and physical InternalEnergy u.

1. Adiabatic expansion, flat LCDM (omega_m 0.3, omega_lambda 0.7, omega_b 0.05), gamma = 1.4 (so
   that the hydro kick factor differs from the drift factor): an 8^3 dark-matter lattice and an
   8^3 gas lattice offset by half a cell (every particle a centre of inversion: an equilibrium),
   periodic gravity by direct summation with Ewald, z = 45 to 0 in 50 steps. Pure Hubble
   expansion leaves the comoving density, the momenta and u~ = a^(3 (gamma - 1)) u unchanged, so
   the peculiar velocities stay 0 and u = u0 (a / a0)^(-3 (gamma - 1)). The SPH forces vanish to
   rounding; gravity leaves the interpolation errors of the Ewald table, which move the particles
   a little (measured: rms peculiar velocity at most 3.2e-4 of the Hubble velocity across one
   lattice spacing; the tree, theta 0.8, gives ~5e-3, which is why this uses direct summation),
   and the pdV of those motions changes u by (gamma - 1) delta rho / rho (measured at most 4.4e-4
   at z = 0). Limits: u on the law to 2e-3 for every particle, peculiar velocities below 1e-3 of
   that Hubble velocity; a wrong power of a in any conversion or factor misses by far more. The
   same in EdS with gamma = 5/3 (T ~ a^-2), gas only, no gravity: exact to rounding (limit 1e-12,
   measured 2e-16).
2. A dynamic case with an exact counterpart: in EdS with gamma = 5/3 and no gravity the comoving
   equations in the time s = int dt / a^2 (the drift factor) are exactly the ordinary SPH
   equations for x, p and u~ (the hydro kick and energy factors are then both int dt / a^2),
   apart from the viscosity's Hubble flow; with alpha = beta = 0 a comoving run from z = 45 must
   reproduce a static SPH run of the same particles (u = u~) at s(z). A 16^3 gas glass (`multizoom
   ic glass`), which is far from an SPH equilibrium with 25 neighbours (kernel densities scatter
   by 7%): the particles move at ~10% of the sound speed and u changes by up to 20%, so the
   comparison tests the pressure kicks, the energy equation and the conversions on a flow, not a
   gas at rest. c~ = 0.08: the gas crosses a kernel ~8 times between z = 45 and 5 (400 and 800
   comoving steps, Courant number <= 0.16; the static run: 870 steps of ds = 0.01). The runs take
   different steps in s (the comoving ones ds = dt / a^2, large early), so they agree to the
   comoving runs' integration error, which must fall as dt^2. Checks at z = 20, 10, 5: rms
   differences of positions, momenta and u~ (relative to the rms displacement, rms momentum and
   rms change of u~) below 5% with 800 steps (measured at most 3.6%, momenta at z = 5; 0.3-0.8%
   at z = 20), and 3 to 5.5 times smaller than with 400 steps (measured 3.9-4.4).
3. Restart: the comoving glass run stopped at z = 20 and restarted ends at z = 10 bit for bit
   (Coordinates, Velocities, InternalEnergy, Density, SmoothingLength) like the unbroken run.
"""

import os

import h5py
import numpy as np

import common as c

G53, CT, A0 = 5.0 / 3.0, 0.08, 1 / 46


def gas_u(a0, gamma, ct):
    """Physical u at a0 for the entropic sound speed ct (c~^2 = gamma (gamma - 1) u~)."""
    return ct ** 2 / (gamma * (gamma - 1)) * a0 ** (-3 * (gamma - 1))


def eds_s(a):
    """s = int dt / a^2 from A0 to a in EdS with H0 = 1: 2 (A0^-1/2 - a^-1/2)."""
    return 2 * (A0 ** -0.5 - a ** -0.5)


def glass(exe, d):
    cfg = c.write_config(os.path.join(d, "glass.yaml"), {
        "output": {"file": "glass.hdf5"}, "units": {"G": 1.0},
        "glass": {"n_side": 16, "box": 1.0, "mass": 3.0 / (8 * np.pi), "seed": 5,
                  "species": "gas", "u": gas_u(A0, G53, CT)}})
    c.run_ok([exe, "ic", "glass", cfg], quiet=True)
    return os.path.join(d, "glass.hdf5")


def run_config(d, ics, name, cosmology, dt, redshifts, gamma, gravity=False, hydro=None):
    return c.write_config(os.path.join(d, f"{name}.yaml"), {
        "ics": {"file": ics},
        "box": {"periodic": True},
        "units": {"G": 1.0},
        "cosmology": dict({"enabled": True, "hubble0": 1.0, "z_begin": 45}, **cosmology),
        "time": {"dt": dt},
        "output": {"dir": os.path.join(d, name), "redshifts": redshifts},
        "gravity": {"softening": 0.01, "method": "direct"} if gravity else {"enabled": False},
        "hydro": dict({"gamma": gamma}, **(hydro or {})),
        "threads": 2})


EDS = {"omega_m": 1.0, "omega_lambda": 0.0, "omega_b": 1.0}
EDS_DT = 2.0 / 3.0 * ((1 / 6) ** 1.5 - A0 ** 1.5) / 400  # 400 steps from z = 45 to 5


def lattice_ics(path, n, a0, gamma, ct, dm=True, om=0.3, ob=0.05):
    g1 = (np.arange(n) + 0.25) / n
    X, Y, Z = np.meshgrid(g1, g1, g1, indexing="ij")
    q = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    m = om * 3.0 / (8 * np.pi) / n ** 3  # the mean matter density for H0 = G = 1
    species = [(0, (q + 0.5 / n) % 1.0, m * ob / om if dm else m, 1)]
    if dm:
        species.append((1, q, m * (om - ob) / om, n ** 3 + 1))
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        h.attrs["NumPart_ThisFile"] = np.array([n ** 3, n ** 3 if dm else 0, 0, 0, 0, 0],
                                               dtype=np.uint64)
        h.attrs["NumPart_Total"] = h.attrs["NumPart_ThisFile"]
        h.attrs["MassTable"] = np.zeros(6)
        h.attrs["BoxSize"] = 1.0
        h.attrs["Time"] = a0
        h.attrs["Redshift"] = 1 / a0 - 1
        for t, pos, mass, first in species:
            g = f.create_group(f"PartType{t}")
            g["Coordinates"] = pos
            g["Velocities"] = np.zeros_like(pos)
            g["ParticleIDs"] = np.arange(first, first + n ** 3, dtype=np.uint64)
            g["Masses"] = np.full(n ** 3, mass)
            if t == 0:
                g["InternalEnergy"] = np.full(n ** 3, gas_u(a0, gamma, ct))


def check_law(snap, u0, gamma, tol, tol_v, v_scale):
    """u against u0 (a / A0)^(-3 (gamma - 1)) and the rms peculiar velocity against v_scale(a)."""
    a = c.header(snap)["Time"]
    p = c.read_particles(snap, 0)
    dev = np.abs(p["InternalEnergy"] / (u0 * (a / A0) ** (-3 * (gamma - 1))) - 1).max()
    v = p["Velocities"] * np.sqrt(a)  # peculiar velocities
    vrel = np.sqrt((v ** 2).sum(axis=1).mean()) / v_scale(a)
    print(f"  z = {1 / a - 1:.3g}: max |u / u_law - 1| {dev:.2e}, rms v_pec / scale {vrel:.2e}")
    c.check(dev < tol and vrel < tol_v, f"{snap}: u off the law by {dev}, peculiar v {vrel}")


def adiabatic(exe, scratch):
    # LCDM, gamma 1.4, gas and dark matter, gravity; c~ = 0.005 keeps the Courant number of the
    # first steps (c dt / (a H), c = c~ a^-0.6) at 0.1.
    om, ol, n = 0.3, 0.7, 8
    for name, cosmo, gamma, ct, dm, dt, zs in (
            ("lcdm", {}, 1.4, 0.005, True, 0.0194, [10, 1, 0]),
            ("eds", EDS, G53, CT, False, EDS_DT, [20, 10, 5])):
        d = os.path.join(scratch, name)
        os.makedirs(d)
        ics = os.path.join(d, "ics.hdf5")
        lattice_ics(ics, n, A0, gamma, ct, dm)
        r = c.run_ok([exe, "run", run_config(d, ics, "run", dict(cosmo, z_end=zs[-1]), dt, zs,
                                             gamma, gravity=dm)])
        print(f"{name} lattice{'s with gravity' if dm else ''}, gamma {gamma:.4g} "
              f"({r.wall:.1f} s):")

        def hubble_flow(a):
            E = np.sqrt(om / a ** 3 + ol) if dm else a ** -1.5
            return a * E / n  # a H(a) times the comoving lattice spacing

        for i in range(3):
            check_law(os.path.join(d, "run", f"snapshot_{i:04d}.hdf5"), gas_u(A0, gamma, ct),
                      gamma, 2e-3 if dm else 1e-12, 1e-3 if dm else 1e-12, hubble_flow)


def glass_mapping(exe, scratch):
    d = os.path.join(scratch, "glass")
    os.makedirs(d)
    ics = glass(exe, d)
    inviscid = {"alpha": 0.0, "beta": 0.0}
    for name, dt in (("run", EDS_DT), ("half", EDS_DT / 2)):
        r = c.run_ok([exe, "run", run_config(d, ics, name, dict(EDS, z_end=5), dt, [20, 10, 5],
                                             G53, hydro=inviscid)])
        print(f"EdS glass, comoving, {round(EDS_DT / dt) * 400} steps ({r.wall:.1f} s)")
    # The static counterpart: u = u~, outputs at s(z).
    static_ics = os.path.join(d, "static_ics.hdf5")
    with h5py.File(ics, "r") as f, h5py.File(static_ics, "w") as g:
        for k in f:
            f.copy(k, g)
        g["PartType0/InternalEnergy"][...] = f["PartType0/InternalEnergy"][...] * A0 ** 2
    s = [eds_s(1 / (1 + z)) for z in (20, 10, 5)]
    cfg = c.write_config(os.path.join(d, "static.yaml"), {
        "ics": {"file": static_ics}, "box": {"periodic": True}, "units": {"G": 1.0},
        "time": {"begin": 0.0, "end": s[-1], "dt": 0.01}, "output": {"dir": "static",
                                                                    "times": s},
        "gravity": {"enabled": False}, "hydro": dict({"gamma": G53}, **inviscid), "threads": 2})
    r = c.run_ok([exe, "run", cfg])
    print(f"EdS glass, static in s = int dt / a^2 ({r.wall:.1f} s):")
    q = c.read_particles(ics, 0)
    u0 = q["InternalEnergy"] * A0 ** 2

    def differences(run, i, a):
        cm = c.read_particles(os.path.join(d, run, f"snapshot_{i:04d}.hdf5"), 0)
        st = c.read_particles(os.path.join(d, "static", f"snapshot_{i:04d}.hdf5"), 0)
        disp = (st["Coordinates"] - q["Coordinates"] + 0.5) % 1.0 - 0.5
        ex = np.sqrt((((cm["Coordinates"] - st["Coordinates"] + 0.5) % 1.0 - 0.5) ** 2)
                     .sum(1).mean() / (disp ** 2).sum(1).mean())
        p = cm["Velocities"] * a ** 1.5
        ep = np.sqrt(((p - st["Velocities"]) ** 2).sum(1).mean() /
                     (st["Velocities"] ** 2).sum(1).mean())
        ut = cm["InternalEnergy"] * a ** 2
        eu = np.sqrt(((ut - st["InternalEnergy"]) ** 2).mean() /
                     ((st["InternalEnergy"] - u0) ** 2).mean())
        flow = (np.sqrt((st["Velocities"] ** 2).sum(1).mean()) / CT,
                np.abs(st["InternalEnergy"] / u0 - 1).max())
        return np.array([ex, ep, eu]), flow

    for i, z in enumerate((20, 10, 5)):
        a = 1 / (1 + z)
        e1, (vrel, du) = differences("run", i, a)
        e2, _ = differences("half", i, a)
        print(f"  z = {z} (p / c~ {vrel:.2f}, max |du~/u~| {du:.2f}): rms differences of "
              f"positions, momenta, u~: {e1[0]:.2e} {e1[1]:.2e} {e1[2]:.2e} (400 steps), "
              f"{e2[0]:.2e} {e2[1]:.2e} {e2[2]:.2e} (800); ratios {e1 / e2}")
        c.check(np.all(e2 < 0.05), f"z = {z}: the comoving run departs from its static "
                f"counterpart by {e2}")
        c.check(np.all((e1 / e2 > 3) & (e1 / e2 < 5.5)),
                f"z = {z}: the difference does not fall as dt^2 ({e1 / e2})")
    return d, ics


def restart(exe, d, ics):
    inviscid = {"alpha": 0.0, "beta": 0.0}
    c.run_ok([exe, "run", run_config(d, ics, "part", dict(EDS, z_end=20), EDS_DT, [20], G53,
                                     hydro=inviscid)], quiet=True)
    c.run_ok([exe, "run", run_config(d, ics, "part", dict(EDS, z_end=10), EDS_DT, [20, 10], G53,
                                     hydro=inviscid), "--restart", os.path.join(d, "part")],
             quiet=True)
    x = c.read_particles(os.path.join(d, "run", "snapshot_0001.hdf5"), 0)
    y = c.read_particles(os.path.join(d, "part", "snapshot_0001.hdf5"), 0)
    for key in ("Coordinates", "Velocities", "InternalEnergy", "Density", "SmoothingLength"):
        c.check(np.array_equal(x[key], y[key]), f"restart: {key} differs from the unbroken run")
    print("restart at z = 20: bit-for-bit identical at z = 10")


def body():
    exe, _, scratch = c.args()
    adiabatic(exe, scratch)
    d, ics = glass_mapping(exe, scratch)
    restart(exe, d, ics)


if __name__ == "__main__":
    c.main(body)
