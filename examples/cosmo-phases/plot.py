"""Figures of the section 4.2 experiment: warm and cold gas fractions against redshift, and maps of
both phases at the last snapshot, with and without reionization heating.

Usage: plot.py OUTDIR   (OUTDIR/heated and OUTDIR/unheated, written by run.sh)

Writes OUTDIR/fractions.png, OUTDIR/maps.png and OUTDIR/summary.txt (the warm mass fraction of the
gas at a few redshifts in both runs). The maps are projected gas masses on a 128^2 grid along z
(log scale), warm and cold apart.
"""
import csv
import glob
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def timeline(folder):
    with open(os.path.join(folder, "timeline.csv")) as f:
        rows = list(csv.DictReader(f))
    a = np.array([float(r["time"]) for r in rows])
    warm = np.array([float(r["M_warm"]) for r in rows])
    cold = np.array([float(r["M_cold"]) for r in rows])
    return 1 / a - 1, warm / (warm + cold)


def last_snapshot(folder):
    snaps = sorted(glob.glob(os.path.join(folder, "snapshot_*.hdf5")))
    with h5py.File(snaps[-1], "r") as f:
        g = f["PartType0"]
        return (f["Header"].attrs["Redshift"], float(np.atleast_1d(f["Header"].attrs["BoxSize"])[0]),
                g["Coordinates"][:], g["Masses"][:], g["Phase"][:])


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    runs = [("heated", "with reionization heating"), ("unheated", "without heating")]
    fig, ax = plt.subplots(figsize=(6, 4))
    lines = []
    for name, label in runs:
        z, fw = timeline(os.path.join(out, name))
        ax.plot(1 + z, fw, label=f"warm, {label}")
        ax.plot(1 + z, 1 - fw, ls="--", label=f"cold, {label}")
        at = [f"z={zz:g}: {np.interp(zz, z[::-1], fw[::-1]):.3f}" for zz in (30, 15, 10, 6, 4, 3, 2)
              if z.min() - 1e-6 <= zz <= z.max()]
        lines.append(f"{name}: warm gas mass fraction " + ", ".join(at))
    ax.set_xscale("log")
    ax.invert_xaxis()
    ax.set_xlabel("1 + z")
    ax.set_ylabel("fraction of the gas mass")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fractions.png"), dpi=120)

    fig, axes = plt.subplots(2, 2, figsize=(8, 8))
    for row, (name, label) in enumerate(runs):
        z, box, pos, m, ph = last_snapshot(os.path.join(out, name))
        for col, (phase, pname) in enumerate([(0, "warm"), (1, "cold")]):
            sel = ph == phase
            h, _, _ = np.histogram2d(pos[sel, 0], pos[sel, 1], bins=128, range=[[0, box], [0, box]],
                                     weights=m[sel])
            a = axes[row, col]
            a.imshow(np.log10(h.T + 1e-3 * max(h.max(), 1e-30)), origin="lower",
                     extent=[0, box, 0, box], cmap="inferno")
            a.set_title(f"{pname} gas, {label}, z = {z:.2f}", fontsize=8)
            a.set_xticks([])
            a.set_yticks([])
    fig.tight_layout()
    fig.savefig(os.path.join(out, "maps.png"), dpi=120)
    text = "\n".join(lines) + "\n"
    open(os.path.join(out, "summary.txt"), "w").write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
