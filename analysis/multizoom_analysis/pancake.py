"""The pancake tests of the paper's section 3: profiles along the pancake normal and the zoom
acceptance numbers (pure numpy plus h5py for reading snapshots).

Geometry (`multizoom ic pancake`, docs/ics.md): perpendicular pancakes are the planes x = 0, 1/3,
2/3 (normal x); the tilted ones the planes x + y = 0.5, 1, 1.5 (normal (1, 1, 0) / sqrt 2, spaced
0.354 along it). The normal coordinate xi is measured from the pancake of the zoom example: x - 1/3
(perpendicular), (x + y - 1) / sqrt 2 (tilted). Profiles bin the particles of a cube (the zoom
region shrunk by `margin` on every face, away from the boundary) by xi: mean normal velocity
v_n = v . n per bin, and its dispersion (the standard deviation of v_n in the bin).
"""

import h5py
import numpy as np

SQRT2 = np.sqrt(2.0)

# Per case: the normal, the pancake the coordinate is measured from (a point on it), the zoom
# region of the example (centre, side) and the paper's time.
CASES = {
    "perpendicular": {"normal": np.array([1.0, 0.0, 0.0]), "origin": np.array([1 / 3, 0, 0]),
                      "center": [1 / 3, 0.5, 0.5], "size": 0.5, "time": 0.85},
    "tilted": {"normal": np.array([1.0, 1.0, 0.0]) / SQRT2, "origin": np.array([0.5, 0.5, 0]),
               "center": [0.6, 0.6, 0.5], "size": 0.5, "time": 0.76},
}


def read_gas(path):
    """(positions, velocities, masses) of the PartType0 particles of a snapshot."""
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        return g["Coordinates"][:], g["Velocities"][:], g["Masses"][:]


def normal_coordinate(case, pos):
    """xi: the signed distance from the case's reference pancake along its normal."""
    c = CASES[case]
    return (pos - c["origin"]) @ c["normal"]


def inside(pos, center, size, margin=0.0):
    """Mask of the positions inside the cube of side size - 2 margin around center."""
    lo = np.asarray(center) - size / 2 + margin
    hi = np.asarray(center) + size / 2 - margin
    return np.all((pos >= lo) & (pos < hi), axis=1)


def profile(case, pos, vel, edges, margin):
    """Per bin of xi (edges): (count, mean v_n, std of v_n) of the particles inside the zoom
    region shrunk by margin."""
    c = CASES[case]
    m = inside(pos, c["center"], c["size"], margin)
    xi = normal_coordinate(case, pos[m])
    vn = vel[m] @ c["normal"]
    k = np.digitize(xi, edges) - 1
    nb = len(edges) - 1
    n = np.bincount(k[(k >= 0) & (k < nb)], minlength=nb)
    ok = (k >= 0) & (k < nb)
    s1 = np.bincount(k[ok], weights=vn[ok], minlength=nb)
    s2 = np.bincount(k[ok], weights=vn[ok] ** 2, minlength=nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = s1 / n
        std = np.sqrt(np.maximum(s2 / n - mean**2, 0.0))
    return n, mean, std


def xi_range(case, margin):
    """The range of xi covered by the shrunk region (its corners' extremes)."""
    c = CASES[case]
    h = c["size"] / 2 - margin
    corners = np.array([[sx, sy, sz] for sx in (-h, h) for sy in (-h, h) for sz in (-h, h)])
    xi = normal_coordinate(case, np.asarray(c["center"]) + corners)
    return xi.min(), xi.max()


# Bins along the normal are at least this many mean particle spacings of the high-resolution run
# wide: SPH spreads a shock over 2-3 spacings, and narrower bins measure where inside a spacing
# the shock sits, which changes with the splitting's random seed alone (paper-resolution
# perpendicular pancake, three seeds: RMS ratio 0.59 / 0.87 / 1.10 with 16 bins of 1.25
# spacings, 0.14 / 0.20 / 0.20 with 8 bins of 2.5 spacings).
BIN_SPACINGS = 2.5


def default_bins(case, n_high, margin=0.05):
    """Number of bins of at least BIN_SPACINGS high-resolution spacings (box 1, n_high
    particles) across the shrunk region's range of xi."""
    lo, hi = xi_range(case, margin)
    return max(3, int((hi - lo) / (BIN_SPACINGS * n_high ** (-1 / 3))))


def acceptance(case, snaps, nbins=None, margin=0.05, min_count=8):
    """The zoom acceptance numbers from snapshots {'highres', 'lowres', 'zoom'}: binned v_n
    profiles in the zoom region shrunk by margin (nbins: default_bins of the high-resolution
    run), RMS(zoom - highres) and RMS(lowres - highres) over the bins holding at least min_count
    particles in every run, and the dispersion ratio zoom / highres at the reference pancake's
    centre (|xi| below one bin), in its two shocks (the bins of steepest mean-velocity gradient
    of the high-res profile on each side) and at the region's centre. Returns a dict (profiles
    included, for the figures)."""
    if nbins is None:
        nbins = default_bins(case, len(read_gas(snaps["highres"])[2]), margin)
    lo, hi = xi_range(case, margin)
    edges = np.linspace(lo, hi, nbins + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    prof = {k: profile(case, *read_gas(v)[:2], edges, margin) for k, v in snaps.items()}
    good = np.ones(nbins, bool)
    for n, _, _ in prof.values():
        good &= n >= min_count
    vh, vl, vz = (prof[k][1] for k in ("highres", "lowres", "zoom"))
    rms_zoom = float(np.sqrt(np.mean((vz - vh)[good] ** 2)))
    rms_low = float(np.sqrt(np.mean((vl - vh)[good] ** 2)))
    sh, sz = prof["highres"][2], prof["zoom"][2]
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = sz / sh
    width = edges[1] - edges[0]
    centre = good & (np.abs(mid) <= width)
    grad = np.gradient(vh, mid)
    shocks = []
    for side in (mid < -width / 2, mid > width / 2):
        sel = np.where(good & side)[0]
        if len(sel):
            shocks.append(int(sel[np.argmin(grad[sel])]))
    xc = normal_coordinate(case, np.asarray(CASES[case]["center"])[None, :])[0]
    region_centre = good & (np.abs(mid - xc) <= width)
    return {
        "edges": edges, "mid": mid, "good": good, "profiles": prof,
        "rms_zoom": rms_zoom, "rms_low": rms_low,
        "ratio": rms_zoom / rms_low if rms_low > 0 else np.inf,
        "disp_ratio": ratio,
        "disp_centre": float(np.nanmean(ratio[centre])) if centre.any() else np.nan,
        "disp_shocks": [float(ratio[i]) for i in shocks],
        "shock_xi": [float(mid[i]) for i in shocks],
        "disp_region_centre": float(np.nanmean(ratio[region_centre])) if region_centre.any()
        else np.nan,
        "margin": margin,
    }


def report(case, a):
    """The acceptance numbers as printed lines."""
    return "\n".join([
        f"pancake {case}: v_n profile in the zoom box shrunk by {a['margin']} "
        f"({int(a['good'].sum())} of {len(a['mid'])} bins of width "
        f"{a['edges'][1] - a['edges'][0]:.3g}):",
        f"  RMS(zoom - highres) = {a['rms_zoom']:.4g}   RMS(lowres - highres) = "
        f"{a['rms_low']:.4g}   ratio {a['ratio']:.3f} (acceptance: <= 0.5)",
        "  velocity dispersion zoom / highres: pancake centre "
        f"{a['disp_centre']:.2f}, shocks " +
        ", ".join(f"{r:.2f} (xi {x:+.3f})" for r, x in zip(a["disp_shocks"], a["shock_xi"])) +
        f", region centre {a['disp_region_centre']:.2f}",
    ])
