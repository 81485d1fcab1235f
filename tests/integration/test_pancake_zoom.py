#!/usr/bin/env python3
"""The zoom acceptance of the paper's section 3: examples/pancake/run.sh for the tilted and the
perpendicular pancake (high resolution, low resolution recording the sub-box of side 0.5, the zoom
from the high-resolution ICs by `multizoom zoom`), at the resolution given as the argument
(PANCAKE_RES: small, medium, paper or "LOW HIGH").

Criterion (the issue's, not loosened): in the zoom box shrunk by 0.05 on every face (away from the
boundary, where the paper's Fig 3 shows the low-resolution inflow spoiling the left-hand shock), the
mean velocity along the pancake normal, in bins of 2.5 high-resolution spacings along it (narrower
bins measure the sub-spacing position of the shocks, which changes with the splitting seed alone:
analysis/multizoom_analysis/pancake.py), must be closer to the high-resolution
one in the zoom than in the low-resolution run by a factor two: RMS(zoom - highres) <=
0.5 RMS(lowres - highres) over the bins holding at least 8 particles in every run. The velocity
dispersion ratio zoom / highres is printed (the paper finds 2-3 in the shocks, 5 or more at the
pancake's centre), not checked.
"""

import os
import sys

import common as c
from multizoom_analysis import pancake


def body():
    exe, _, scratch = c.args()
    res = sys.argv[4] if len(sys.argv) > 4 else "paper"
    repo = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    failures = []
    for case in ("tilted", "perpendicular"):
        out = f"{scratch}/{case}"
        env = {"MULTIZOOM": exe, "THREADS": "2", "PANCAKE_RES": res}
        c.run_ok(["bash", f"{repo}/examples/pancake/run.sh", case, out], env=env, timeout=7000)
        snaps = {r: sorted(os.path.join(out, r, f) for f in os.listdir(os.path.join(out, r))
                           if f.startswith("snapshot_"))[-1]
                 for r in ("highres", "lowres", "zoom")}
        a = pancake.acceptance(case, snaps)
        print(pancake.report(case, a), flush=True)
        if not a["ratio"] <= 0.5:
            failures.append(f"{case}: RMS(zoom - highres) / RMS(lowres - highres) = "
                            f"{a['ratio']:.3f} > 0.5")
    c.check(not failures, "; ".join(failures))


if __name__ == "__main__":
    c.main(body)
