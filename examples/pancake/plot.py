#!/usr/bin/env python3
"""Figures 2-4 of the paper's section 3 for one pancake case, and the acceptance numbers.

Usage: plot.py tilted|perpendicular OUTDIR   (OUTDIR/{highres,lowres,zoom}/snapshot_*.hdf5: the last
snapshot of each run is used). Writes OUTDIR/fig2_particles.png (a slab |z - 0.5| < 0.05 of the
full high-resolution box, and of the zoom box in the three runs), fig3_velocity.png (mean velocity
along the pancake normal, binned along it, in the zoom box away from its faces) and
fig4_dispersion.png (its dispersion, high resolution against zoom); prints the acceptance numbers.
"""

import glob
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "analysis"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from multizoom_analysis import pancake  # noqa: E402

RUNS = ("highres", "lowres", "zoom")


def last_snapshot(d):
    s = sorted(glob.glob(os.path.join(d, "snapshot_*.hdf5")))
    if not s:
        sys.exit(f"plot.py: no snapshot in {d}")
    return s[-1]


def fig2(case, snaps, out):
    c = pancake.CASES[case]
    lo = np.asarray(c["center"]) - c["size"] / 2
    fig, ax = plt.subplots(2, 3, figsize=(11, 7.5))
    gs = ax[0, 0].get_gridspec()
    for a in ax[0]:
        a.remove()
    top = fig.add_subplot(gs[0, :])
    panels = [(top, "highres", "high resolution, full box", (0, 1))] + [
        (ax[1, i], r, f"{r}, zoom box", (lo[0], lo[0] + c["size"])) for i, r in enumerate(RUNS)]
    for a, run, title, lim in panels:
        pos = pancake.read_gas(snaps[run])[0]
        m = np.abs(pos[:, 2] - 0.5) < 0.05
        a.scatter(pos[m, 0], pos[m, 1], s=1.5, c="k", lw=0)
        a.set_xlim(*lim)
        a.set_ylim(*((0, 1) if run == "highres" and lim == (0, 1) else (lo[1], lo[1] + c["size"])))
        a.set_aspect("equal")
        a.set_title(title, fontsize=9)
        if lim == (0, 1):
            a.add_patch(plt.Rectangle(lo[:2], c["size"], c["size"], fill=False, ec="r", lw=1))
    fig.suptitle(f"{case} pancake, |z - 0.5| < 0.05")
    fig.savefig(os.path.join(out, "fig2_particles.png"), dpi=110)
    plt.close(fig)


def fig34(case, a, out, fine):
    """Figs 3 and 4: the profiles in the fine bins of `fine` (lines) and the acceptance's bins
    of `a` (markers)."""
    mid = fine["mid"]
    styles = {"highres": "k-", "lowres": "b--", "zoom": "r-"}
    colours = {"highres": "k", "lowres": "b", "zoom": "r"}
    fig, ax = plt.subplots(figsize=(6, 4))
    for run in RUNS:
        ax.plot(mid, fine["profiles"][run][1], styles[run], lw=1, label=f"{run} ({len(mid)} bins)")
        ax.plot(a["mid"], a["profiles"][run][1], "o", color=colours[run], ms=4)
    ax.set_xlabel("coordinate along the pancake normal")
    ax.set_ylabel("mean v along the normal")
    ax.set_title(f"{case}: RMS zoom-high {a['rms_zoom']:.3g}, low-high {a['rms_low']:.3g} "
                 f"(markers: the {len(a['mid'])} acceptance bins)", fontsize=9)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig3_velocity.png"), dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4))
    for run in ("highres", "zoom"):
        ax.plot(mid, fine["profiles"][run][2], styles[run], lw=1, label=run)
        ax.plot(a["mid"], a["profiles"][run][2], "o", color=colours[run], ms=4)
    ax.set_xlabel("coordinate along the pancake normal")
    ax.set_ylabel("dispersion of v along the normal")
    ax.set_yscale("log")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig4_dispersion.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in pancake.CASES:
        sys.exit("usage: plot.py tilted|perpendicular OUTDIR")
    case, out = sys.argv[1:]
    snaps = {r: last_snapshot(os.path.join(out, r)) for r in RUNS}
    a = pancake.acceptance(case, snaps)
    fig2(case, snaps, out)
    fig34(case, a, out, pancake.acceptance(case, snaps, nbins=24, min_count=1))
    print(pancake.report(case, a))
    other = {n: pancake.acceptance(case, snaps, nbins=n)["ratio"] for n in (8, 12, 16)}
    print("  (the ratio with 8 / 12 / 16 bins: " +
          " / ".join(f"{r:.3f}" for r in other.values()) + ")")


if __name__ == "__main__":
    main()
