"""Initial conditions of the cooling example: a uniform periodic box of gas at rest.

Usage: make_ics.py OUT.hdf5 N_H_CM3 T0_K [--n N] [--metallicity Z]

An n^3 lattice (default 6^3) of equal-mass gas particles in a box of 1 kpc (internal units:
kpc, 1e10 Msun, km/s; run.yaml) at hydrogen number density N_H_CM3 (hydrogen mass fraction 0.76)
and temperature T0_K. The specific energy is that of fully ionised gas, mu = 4 / (3 + 5 X)
(accurate at 1e6 K; the analysis starts from the energy actually written, not from T0).
"""
import argparse

import h5py
import numpy as np

KPC, MSUN, KMS = 3.085678e21, 1.98847e33, 1.0e5
M_UNIT, L_UNIT = 1e10 * MSUN, KPC
K_B, M_P, X = 1.380649e-16, 1.67262192369e-24, 0.76


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("n_h", type=float)
    ap.add_argument("t0", type=float)
    ap.add_argument("--n", type=int, default=6)
    ap.add_argument("--metallicity", type=float, default=0.0)
    a = ap.parse_args()
    rho_cgs = a.n_h * M_P / X
    rho = rho_cgs / (M_UNIT / L_UNIT**3)
    n = a.n
    side = 1.0
    g = (np.arange(n) + 0.5) * side / n
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    pos = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    npart = len(pos)
    mu = 4.0 / (3.0 + 5.0 * X)
    u = 1.5 * K_B * a.t0 / (mu * M_P) / KMS**2
    with h5py.File(a.out, "w") as f:
        h = f.create_group("Header")
        h.attrs["BoxSize"] = side
        h.attrs["Time"] = 0.0
        h.attrs["Redshift"] = 0.0
        h.attrs["NumPart_ThisFile"] = np.array([npart, 0, 0, 0, 0, 0], dtype=np.uint32)
        h.attrs["NumPart_Total"] = np.array([npart, 0, 0, 0, 0, 0], dtype=np.uint64)
        h.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.uint32)
        h.attrs["MassTable"] = np.zeros(6)
        h.attrs["NumFilesPerSnapshot"] = 1
        g0 = f.create_group("PartType0")
        g0["Coordinates"] = pos
        g0["Velocities"] = np.zeros_like(pos)
        g0["ParticleIDs"] = np.arange(1, npart + 1, dtype=np.uint64)
        g0["Masses"] = np.full(npart, rho * side**3 / npart)
        g0["InternalEnergy"] = np.full(npart, u)
        g0["Metallicity"] = np.full(npart, a.metallicity)


if __name__ == "__main__":
    main()
