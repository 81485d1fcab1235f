#!/usr/bin/env python3
"""Lagrangian radii of the Plummer sphere in every snapshot, against the analytic profile.

For a Plummer sphere of scale radius a the radius enclosing a mass fraction f is
r(f) = a / sqrt(f^(-2/3) - 1). An equilibrium sphere keeps these radii; the plot shows the
10, 25, 50, 75 and 90 % radii (about the centre of mass) of each snapshot as points and the analytic
values as lines. Writes OUTDIR/lagrangian.png and prints the largest relative deviation.

Usage: /usr/bin/python3 plot_lagrangian.py OUTDIR
"""
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as ticker  # noqa: E402
import numpy as np  # noqa: E402

FRACTIONS = (0.1, 0.25, 0.5, 0.75, 0.9)


def lagrangian_radii(path):
    with h5py.File(path, "r") as f:
        t = float(f["Header"].attrs["Time"])
        pos, mass = [], []
        for name, g in f.items():
            if name.startswith("PartType"):
                pos.append(g["Coordinates"][:])
                mass.append(g["Masses"][:])
        params = f["Parameters"].attrs
        a = float(params["PlummerScaleRadius"]) if "PlummerScaleRadius" in params else None
    pos, mass = np.concatenate(pos), np.concatenate(mass)
    com = (pos * mass[:, None]).sum(0) / mass.sum()
    r = np.linalg.norm(pos - com, axis=1)
    order = np.argsort(r)
    cum = np.cumsum(mass[order]) / mass.sum()
    return t, np.interp(FRACTIONS, cum, r[order]), a


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    snaps = sorted(out.glob("snapshot_*.hdf5"))
    if not snaps:
        sys.exit(f"{out}: no snapshot_*.hdf5")
    _, _, a = lagrangian_radii(out / "ics.hdf5") if (out / "ics.hdf5").exists() else (0, 0, None)
    a = a if a is not None else 3 * np.pi / 16
    rows = [lagrangian_radii(s)[:2] for s in snaps]
    times = np.array([r[0] for r in rows])
    radii = np.array([r[1] for r in rows])
    exact = a / np.sqrt(np.asarray(FRACTIONS) ** (-2.0 / 3.0) - 1.0)

    fig, ax = plt.subplots(figsize=(8.5, 4.5), constrained_layout=True)
    for k, f in enumerate(FRACTIONS):
        ax.plot(times, radii[:, k], "o", color=f"C{k}", label=f"{f:.0%} of the mass")
        ax.axhline(exact[k], color=f"C{k}", lw=0.8, ls="--")
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(ticker.LogLocator(subs=(1.0, 2.0, 3.0, 5.0)))
    ax.yaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
    ax.yaxis.set_minor_formatter(ticker.NullFormatter())
    ax.set_xlabel("time")
    ax.set_ylabel("Lagrangian radius")
    ax.set_title(f"Plummer sphere, a = {a:.4g}: snapshots (points), analytic (dashed)")
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    png = out / "lagrangian.png"
    fig.savefig(png, dpi=120)
    dev = np.abs(radii / exact - 1.0)
    print(f"max relative deviation of the Lagrangian radii from the analytic profile: "
          f"{dev.max():.3f} (50% radius: {dev[:, 2].max():.3f})")
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
