#!/usr/bin/env python3
"""Energy and momentum conservation of a run, from OUTDIR/timeline.csv.

Plots the relative energy error |E(t) - E(0)| / |E(0)| and the momentum error
|p(t) - p(0)| / sum(m |v|) against time, writes OUTDIR/energy.png and prints the maxima.
With --max-energy-error X the script exits with status 1 when the energy error exceeds X.

Usage: /usr/bin/python3 plot_energy.py OUTDIR [--max-energy-error X]
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("outdir", type=pathlib.Path)
    ap.add_argument("--max-energy-error", type=float, default=None)
    args = ap.parse_args()

    csv = args.outdir / "timeline.csv"
    t = np.genfromtxt(csv, delimiter=",", names=True)
    if t.size < 2:
        sys.exit(f"{csv}: fewer than two rows")
    time, e = t["time"], t["E_total"]
    de = np.abs(e - e[0]) / abs(e[0])
    p = np.stack([t["p_x"], t["p_y"], t["p_z"]], axis=1)
    dp_abs = np.linalg.norm(p - p[0], axis=1)
    # Momentum scale: sum m|v| when the timeline has it (a total momentum near zero is no scale).
    scale = t["sum_m_abs_v"] if "sum_m_abs_v" in t.dtype.names else np.full_like(time, 1.0)
    dp = dp_abs / np.where(scale > 0, scale, 1.0)

    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True, constrained_layout=True)
    ax[0].semilogy(time[1:], np.maximum(de[1:], 1e-17), lw=0.8)
    ax[0].set_ylabel(r"$|E - E_0| / |E_0|$")
    ax[0].set_title(f"{args.outdir.name}: {len(time) - 1} steps, E0 = {e[0]:.6g}")
    ax[0].grid(True, which="both", alpha=0.3)
    ax[1].semilogy(time[1:], np.maximum(dp[1:], 1e-17), lw=0.8, color="C1")
    ax[1].set_ylabel(r"$|\mathbf{p} - \mathbf{p}_0| / \sum m|\mathbf{v}|$")
    ax[1].set_xlabel("time")
    ax[1].grid(True, which="both", alpha=0.3)
    png = args.outdir / "energy.png"
    fig.savefig(png, dpi=120)

    i = int(np.argmax(de))
    print(f"E0 = {e[0]:.10g}, E_end = {e[-1]:.10g}")
    print(f"max relative energy error: {de[i]:.3e} (at t = {time[i]:g})")
    print(f"max relative momentum error: {dp.max():.3e}")
    print(f"wrote {png}")
    if args.max_energy_error is not None and de[i] > args.max_energy_error:
        print(f"FAIL: energy error {de[i]:.3e} > {args.max_energy_error:g}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
