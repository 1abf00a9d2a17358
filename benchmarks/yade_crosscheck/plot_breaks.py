"""Map of the broken bonds of the bearing-zone scene (result.md, section 4), YADE and ctdem.

    python benchmarks/yade_crosscheck/plot_breaks.py [--yade-breaks CSV] [--sim H5] \
        [--yade-curve CSV] [--bearing-mm H] [--out PNG]

Bond midpoints (initial positions) coloured by when the bond broke: up to the local maximum
before the first load drop of more than 10 %, in the 2,000 steps after it, up to the peak,
after the peak; the
bearing zones are shaded.  Needs sim_bearing.h5 from ``run.py --tag _bearing``.
"""

import argparse
from pathlib import Path

import h5py
import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
ap = argparse.ArgumentParser()
ap.add_argument("--yade-breaks", default=str(HERE / "yade_bearing_breaks.csv"))
ap.add_argument("--yade-curve", default=str(HERE / "yade_bearing_curve.csv"))
ap.add_argument("--sim", default=str(HERE / "sim_bearing.h5"))
ap.add_argument("--bearing-mm", type=float, default=4.0)
ap.add_argument("--out", default=str(HERE / "breaks_bearing.png"))
args = ap.parse_args()

curve = pd.read_csv(args.yade_curve)
P = curve["P_N"].to_numpy()
run_max = np.maximum.accumulate(P)
drop = int(np.flatnonzero((P < 0.9 * run_max) & (run_max > 5))[0])
s_drop0 = int(curve["step"][int(np.argmax(P[:drop + 1]))])  # the first local maximum
s_drop1 = int(curve["step"][drop + 20])                       # 2,000 steps later
s_peak = int(curve["step"][int(np.argmax(P))])
with h5py.File(args.sim) as h5:
    x0, y0 = h5["particles/x0"][()], h5["particles/y0"][()]
    bi, bj, bstep = h5["bonds/i"][()], h5["bonds/j"][()], h5["bonds/break_step"][()]
xm, ym = 0.5e3 * (x0[bi] + x0[bj]), 0.5e3 * (y0[bi] + y0[bj])
yb = pd.read_csv(args.yade_breaks)
key = dict(zip(zip(bi, bj), range(bi.size)))
ystep = np.full(bi.size, -1)
ystep[[key[(i, j)] for i, j in zip(yb["i"], yb["j"])]] = yb["break_row_step"]
fig, axes = plt.subplots(1, 2, figsize=(10, 5))
classes = [("up to the first local maximum", 0, s_drop0, "tab:green"),
           ("first drop, 2,000 steps (side crack)", s_drop0, s_drop1, "tab:orange"),
           ("up to the peak", s_drop1, s_peak, "tab:red"),
           ("after the peak", s_peak, 10 ** 12, "0.6")]
for ax, (name, st) in zip(axes, (("YADE 2023.02a", ystep), ("ctdem (yade_compat)", bstep))):
    ax.add_patch(plt.Circle((0, 0), 25, fill=False, color="k", lw=0.5))
    for sign in (1, -1):
        ax.axhspan(sign * (25 - args.bearing_mm), sign * 25, color="b", alpha=0.08)
    ax.plot(xm, ym, ",", color="0.85")
    for label, lo, hi, color in classes:
        sel = (st > lo) & (st <= hi) if lo else (st >= 0) & (st <= hi)
        ax.plot(xm[sel], ym[sel], "o", ms=3, color=color, label=f"{label} ({sel.sum()})")
    ax.set_aspect("equal")
    ax.set_title(name)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.legend(fontsize=7, loc="lower left")
fig.suptitle(f"broken bonds; first drop at step {s_drop0}, peak at step {s_peak}")
fig.tight_layout()
fig.savefig(args.out, dpi=110)
print("wrote", args.out)
