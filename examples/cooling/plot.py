"""Analysis of the cooling example: the code's cooling against an independent integration.

Usage: plot.py OUTDIR

OUTDIR holds one run folder per density (nH_*/, written by run.sh). For each, the mass-weighted
mean temperature of the gas in every snapshot is compared with an integration of the same cooling
law written here, not in the code: the Wiersma, Schaye & Smith (2009) CIE table read from
data/cooling/wiersma09_cie.txt (H+He for the helium abundance of X = 0.76, interpolated between
its columns, plus the metals column times Z / Z_sun), interpolated linearly in log T - log Lambda,
du/dt = -Lambda(T) n_H^2 / rho at the density the code used (the snapshots' Density), integrated by
scipy's Radau method (rtol 1e-10) from the energy of the first snapshot. Writes
OUTDIR/cooling_history.png, OUTDIR/cooling_curve.png (the code's Lambda, from `multizoom docs
cooling`, against the published table) and OUTDIR/cooling_summary.txt; exits 1 when the mean
temperature differs by more than 3 % from the reference at any snapshot above 1.2 T_cold, or the
warm-to-cold transition happens more than one step away from the reference's.
"""
import glob
import os
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

K_B, M_P = 1.380649e-16, 1.67262192369e-24
HELIUM = np.array([0.0786528, 0.0830474, 0.0875605, 0.0921968, 0.0969616, 0.10186, 0.106898])
HERE = os.path.dirname(os.path.abspath(__file__))
TABLE = os.path.join(HERE, "..", "..", "data", "cooling", "wiersma09_cie.txt")
TOLERANCE = 0.03  # the "a few per cent" at 1 Myr steps


def table(x, z_over_zsun):
    """log T, log Lambda / n_H^2 (H+He + metals) and mu from the published table."""
    d = np.loadtxt(TABLE)
    y = (1 - x) / (4 * x)
    c = int(np.clip(np.searchsorted(HELIUM, y) - 1, 0, len(HELIUM) - 2))
    w = np.clip((y - HELIUM[c]) / (HELIUM[c + 1] - HELIUM[c]), 0, 1)
    lam = (1 - w) * d[:, 1 + 2 * c] + w * d[:, 3 + 2 * c]
    ne = (1 - w) * d[:, 2 + 2 * c] + w * d[:, 4 + 2 * c]
    lam = np.maximum(lam, 0) + z_over_zsun * np.maximum(d[:, 15], 0)
    mu = (1 + 4 * y) / (1 + y + ne)
    return d[:, 0], lam, mu


def reference(t_s, u0, rho, x, zz):
    """Mean temperature at times t_s [s] from u0 [erg/g] at density rho [g/cm^3]."""
    T, lam, mu = table(x, zz)
    u_nodes = 1.5 * K_B * T / (mu * M_P)
    lu, lt = np.log(u_nodes), np.log(T)
    pos = lam > 0
    lT_pos, llam = lt[pos], np.log(lam[pos])
    floor = np.exp(lT_pos[0])  # below the lowest node with positive Lambda: no cooling
    n_h = x * rho / M_P

    def temperature(u):
        return np.exp(np.interp(np.log(u), lu, lt))

    def rhs(_t, v):
        Tn = temperature(v[0])
        if Tn <= floor:
            return [0.0]
        return [-np.exp(np.interp(np.log(Tn), lT_pos, llam)) * n_h**2 / rho]

    sol = solve_ivp(rhs, (0, t_s[-1]), [u0], method="Radau", rtol=1e-10, atol=1e-6 * u0,
                    t_eval=t_s, max_step=t_s[-1] / 400)
    return temperature(sol.y[0]), temperature


def run_folder(folder):
    snaps = sorted(glob.glob(os.path.join(folder, "snapshot_*.hdf5")))
    t, u, temp, cold, rho = [], [], [], [], []
    for s in snaps:
        with h5py.File(s, "r") as f:
            par = f["Parameters"].attrs
            g = f["PartType0"]
            m = g["Masses"][:]
            t.append(f["Header"].attrs["Time"] * par["UnitLength_in_cm"] / par["UnitVelocity_in_cm_per_s"])
            u.append(np.sum(m * g["InternalEnergy"][:]) / m.sum() * par["UnitVelocity_in_cm_per_s"]**2)
            temp.append(np.sum(m * g["Temperature"][:]) / m.sum())
            cold.append(np.sum(m * (g["Phase"][:] == 1)) / m.sum())
            rho.append(np.sum(m * g["Density"][:]) / m.sum() * par["UnitMass_in_g"] / par["UnitLength_in_cm"]**3)
            z = np.sum(m * g["Metallicity"][:]) / m.sum()
            x = par["CoolingHydrogenFraction"]
            zsun = par["CoolingSolarMetallicity"]
            t_cold = par["ColdTemperature"]
            dt = par["TimeStep"] * par["UnitLength_in_cm"] / par["UnitVelocity_in_cm_per_s"]
    return dict(t=np.array(t), u=np.array(u), T=np.array(temp), cold=np.array(cold),
                rho=rho[0], x=x, zz=z / zsun, t_cold=t_cold, dt=dt)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    folders = sorted(glob.glob(os.path.join(out, "nH_*")))
    if not folders:
        sys.exit(f"plot.py: no nH_* run folders in {out}")
    myr = 3.15576e13
    fig, ax = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    lines, ok = [], True
    for folder in folders:
        r = run_folder(folder)
        ref, temperature = reference(r["t"], r["u"][0], r["rho"], r["x"], r["zz"])
        own = temperature(r["u"])  # the code's energies, converted here
        hot = ref > 1.2 * r["t_cold"]
        err = np.max(np.abs(own[hot] / ref[hot] - 1)) if hot.any() else 0.0
        dataset = np.max(np.abs(r["T"] / own - 1))  # the Temperature dataset against u
        t_ref = r["t"][np.argmax(ref <= r["t_cold"])] if (ref <= r["t_cold"]).any() else np.inf
        t_code = r["t"][np.argmax(r["cold"] > 0.5)] if (r["cold"] > 0.5).any() else np.inf
        late = abs(t_code - t_ref) / r["dt"] if np.isfinite(t_ref) and np.isfinite(t_code) else (
            0.0 if t_ref == t_code else np.inf)
        n_h = r["x"] * r["rho"] / M_P
        name = os.path.basename(folder)
        lines.append(f"{name}: n_H = {n_h:.3g} cm^-3, T0 = {own[0]:.4g} K, max |T/T_ref - 1| above "
                     f"1.2 T_cold = {err:.2e}, Temperature dataset vs u: {dataset:.1e}, cold at "
                     f"{t_code / myr:.1f} Myr (reference {t_ref / myr:.1f} Myr, {late:.1f} steps)")
        ok = ok and err <= TOLERANCE and late <= 1.0 + 1e-9
        ax[0].loglog(r["t"] / myr, own, "o", ms=3, label=f"multizoom, n_H = {n_h:.2g}")
        ax[0].loglog(r["t"] / myr, ref, "-", lw=1, label=f"independent, n_H = {n_h:.2g}")
        ax[1].semilogx(r["t"] / myr, r["cold"], "-", label=f"n_H = {n_h:.2g}")
    ax[0].axhline(r["t_cold"], color="grey", ls=":", lw=1)
    ax[0].set_title("cold particles keep the energy they had on turning cold", fontsize=8)
    ax[0].set_ylabel("mean T [K]")
    ax[0].legend(fontsize=8)
    ax[1].set_ylabel("cold mass fraction")
    ax[1].legend(fontsize=8)
    ax[1].set_xlabel("t [Myr]")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cooling_history.png"), dpi=120)

    exe = os.environ.get("MULTIZOOM", os.path.join(HERE, "..", "..", "build", "multizoom"))
    csv = subprocess.run([exe, "docs", "cooling"], check=True, capture_output=True, text=True).stdout
    c = np.genfromtxt(csv.splitlines(), delimiter=",", names=True)
    d = np.loadtxt(TABLE)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.loglog(d[:, 0], np.maximum(d[:, 1], 1e-30), "k-", lw=3, alpha=0.3,
              label="Wiersma et al. 2009, H+He (published)")
    ax.loglog(d[:, 0], np.maximum(d[:, 1] + d[:, 15], 1e-30), "b-", lw=3, alpha=0.3,
              label="Wiersma et al. 2009, solar (published)")
    ax.loglog(c["T_K"], np.maximum(c["lambda_wss09_Z0"], 1e-30), "k--", label="multizoom wss09, Z = 0")
    ax.loglog(c["T_K"], np.maximum(c["lambda_wss09_Zsun"], 1e-30), "b--", label="multizoom wss09, Z_sun")
    ax.loglog(c["T_K"], np.maximum(c["lambda_kwh96"], 1e-30), "r-", label="multizoom kwh96")
    ax.set_ylim(1e-24, 1e-21)
    ax.set_xlim(1e4, 1e9)
    ax.set_xlabel("T [K]")
    ax.set_ylabel(r"$\Lambda / n_H^2$ [erg cm$^3$ s$^{-1}$]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cooling_curve.png"), dpi=120)
    text = "\n".join(lines) + f"\n{'PASS' if ok else 'FAIL'} (tolerance {TOLERANCE})\n"
    open(os.path.join(out, "cooling_summary.txt"), "w").write(text)
    print(text, end="")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
