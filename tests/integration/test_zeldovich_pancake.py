#!/usr/bin/env python3
"""The cosmological Zel'dovich pancake: a single plane wave in an expanding Einstein-de Sitter box,
gravity only, against its exact solution before shell crossing.

In one dimension the Zel'dovich approximation is exact until shells cross: with comoving
Lagrangian coordinate q along x, x(q, a) = q + D(a) Psi(q), Psi = -(A / k) sin(k q), k = 2 pi / L,
and in EdS D = a (D(1) = 1), so the snapshot velocity u = p / a^1.5 = a^0.5 dx/dt = H0 Psi(q)
is constant in time. Shells cross when D A = 1: A = 3 puts that at z = 2. Setup: L = 20 Mpc/h,
omega_m = 1, h = 0.7, GADGET units (H0 = 100), from z = 45 to z = 4 (D A = 0.6, a compression of
2.5 at the caustic) in 40 steps of 20 Myr of cosmic time; 16 planes along x of 48 x 48 particles
(in-plane spacing smaller than the plane separation even at z = 4, so that the graininess of the
planes, ~exp(-2 pi d_plane / d_in_plane) ~ 5e-4, stays far below the tolerance), comoving
softening 0.02 Mpc/h, periodic tree gravity with Ewald (opening angle 0.5).
Checks at z = 10 and z = 4: positions (x - q) within 1% of the largest displacement D A / k, and
velocities within 1% of the largest H0 A / k (the issue's 1%); y and z stay unperturbed to 3% of
the in-plane spacing (the tree's transverse force errors, ~0.1% of |a|, are all that moves them,
growing like the displacement itself: measured 0.3% at z = 10, 1.3% at z = 4); and
without the velocities (a wrong IC) the positions miss by far more (the test can fail).

With the argument `gas` (ctest integration.zeldovich_pancake_gas): the same wave with cold gas,
comoving SPH. omega_b = 0.15 of omega_m = 1; 16 planes of 48 x 48 gas particles offset by half a
spacing in every direction from the dark matter, displaced and moving by the same Zel'dovich
solution of their own Lagrangian positions; u = 0.01 (km/s)^2 at z = 45 (c ~ 0.1 km/s against
flow velocities ~100 km/s, so pressure is negligible and both species follow the collisionless
solution). The viscosity must see the Hubble flow: the gas converges in comoving coordinates from
the start, but physically only where D A cos(k q) > 1/2 (z < 5 at the centre), so a viscosity on
p_ij . x_ij alone would brake it early. Checks at z = 10 and 4: gas and dark-matter positions and
velocities within 1% (as above), no drift across the planes.
"""

import os
import sys

import h5py
import numpy as np

import common as c
import test_linear_growth as lg

L, NX, NP, A = 20.0, 16, 48, 3.0
H0 = 100.0
K = 2 * np.pi / L


OMEGA_B, U_GAS, NP_GAS = 0.15, 0.01, NP  # the gas run: baryon fraction, physical u at z = 45 in (km/s)^2


def write_ics(path, with_velocity=True, gas=False, np_=NP):
    """The planes of dark matter (and, with gas, as many gas particles offset by half a spacing in
    every direction), np_^2 particles per plane; returns the Lagrangian positions of each
    species."""
    qx = (np.arange(NX) + 0.5) * L / NX
    qy = (np.arange(np_) + 0.5) * L / np_
    X, Y, Z = np.meshgrid(qx, qy, qy, indexing="ij")
    q = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    qs = {1: q}
    if gas:
        qs[0] = (q + np.array([L / NX, L / np_, L / np_]) / 2) % L
    a0 = 1 / 46
    n = len(q)
    rho = 3 * H0 ** 2 / (8 * np.pi * 43.00917) * 1.0  # omega_m = 1 of the critical density
    fb = OMEGA_B if gas else 0.0
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        counts = np.array([n if gas else 0, n, 0, 0, 0, 0], dtype=np.uint64)
        h.attrs["NumPart_ThisFile"] = counts
        h.attrs["NumPart_Total"] = counts
        h.attrs["MassTable"] = np.zeros(6)
        h.attrs["BoxSize"] = L
        h.attrs["Time"] = a0
        h.attrs["Redshift"] = 45.0
        for t, qt in qs.items():
            psi = -(A / K) * np.sin(K * qt[:, 0])
            pos = qt.copy()
            pos[:, 0] = (qt[:, 0] + a0 * psi) % L
            vel = np.zeros_like(pos)
            if with_velocity:
                vel[:, 0] = H0 * psi
            g = f.create_group(f"PartType{t}")
            g["Coordinates"] = pos
            g["Velocities"] = vel
            g["ParticleIDs"] = np.arange(1, n + 1, dtype=np.uint64) + (n if t == 0 else 0)
            g["Masses"] = np.full(n, rho * L ** 3 / n * (fb if t == 0 else 1 - fb))
            if t == 0:
                g["InternalEnergy"] = np.full(n, U_GAS)
    return qs


def config(d, ics, name, gas=False):
    return c.write_config(os.path.join(d, f"{name}.yaml"), {
        "ics": {"file": ics},
        "box": {"periodic": True},
        "units": lg.UNITS,
        "cosmology": {"enabled": True, "omega_m": 1.0, "omega_lambda": 0.0,
                      "omega_b": OMEGA_B if gas else 0.0, "z_begin": 45, "z_end": 4},
        "time": {"dt": 2 * lg.DT},
        "output": {"dir": os.path.join(d, name), "redshifts": [10, 4]},
        "gravity": {"softening": 0.02, "opening_angle": 0.5},
        "hydro": {"enabled": gas},
        "threads": 2})


def errors(path, q, ptype=1):
    p = c.read_particles(path, ptype)
    a = c.header(path)["Time"]
    psi = -(A / K) * np.sin(K * q[:, 0])
    dx = (p["Coordinates"][:, 0] - (q[:, 0] + a * psi) + L / 2) % L - L / 2
    ex = np.abs(dx).max() / (a * A / K)
    ev = np.abs(p["Velocities"][:, 0] - H0 * psi).max() / (H0 * A / K)
    eyz = np.abs((p["Coordinates"][:, 1:] - q[:, 1:] + L / 2) % L - L / 2).max()
    return a, ex, ev, eyz


def body():
    exe, data, scratch = c.args()
    if sys.argv[4:] == ["gas"]:
        return gas(exe, scratch)
    ics = os.path.join(scratch, "ics.hdf5")
    q = write_ics(ics)[1]
    c.run_ok([exe, "run", config(scratch, ics, "run")])
    for i, z in enumerate((10, 4)):
        a, ex, ev, eyz = errors(os.path.join(scratch, "run", f"snapshot_{i:04d}.hdf5"), q)
        print(f"z = {z}: max position error {ex:.2e}, velocity error {ev:.2e} (of the largest), "
              f"y-z drift {eyz:.1e} Mpc/h")
        c.check(ex < 0.01 and ev < 0.01, f"z = {z}: errors {ex:.3g}, {ev:.3g} above 1%")
        c.check(eyz < 0.03 * L / NP, f"z = {z}: particles drift across the plane ({eyz})")
    bad = os.path.join(scratch, "bad.hdf5")
    write_ics(bad, with_velocity=False)
    c.run_ok([exe, "run", config(scratch, bad, "bad")], quiet=True)
    _, ex, ev, _ = errors(os.path.join(scratch, "bad", "snapshot_0001.hdf5"), q)
    print(f"without the initial velocities: position error {ex:.2f}")
    c.check(ex > 0.1, "a run without the growing-mode velocities also passed")


def gas(exe, scratch):
    """Cold gas and dark matter, comoving SPH (the script's argument `gas`)."""
    gas_ics = os.path.join(scratch, "gas_ics.hdf5")
    qs = write_ics(gas_ics, gas=True, np_=NP_GAS)
    c.run_ok([exe, "run", config(scratch, gas_ics, "gas", gas=True)])
    for i, z in enumerate((10, 4)):
        snap = os.path.join(scratch, "gas", f"snapshot_{i:04d}.hdf5")
        for t, name in ((0, "gas"), (1, "dark matter")):
            a, ex, ev, eyz = errors(snap, qs[t], t)
            print(f"z = {z}, {name} (gas run): max position error {ex:.2e}, velocity error "
                  f"{ev:.2e}, y-z drift {eyz:.1e} Mpc/h")
            c.check(ex < 0.01 and ev < 0.01, f"z = {z}, {name}: errors {ex:.3g}, {ev:.3g} above 1%")
            c.check(eyz < 0.03 * L / NP_GAS, f"z = {z}, {name}: particles drift ({eyz})")


if __name__ == "__main__":
    c.main(body)
