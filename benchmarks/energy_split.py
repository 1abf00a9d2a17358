"""The energy split absorbed / released of an elastic disc, against the DEM runs' own.

Before a disc fractures its internal energy is elastic, and the share of it inside the band
|x| < w/2 about the loaded diameter is set by the band's width and by how narrowly the
loaders bear (Michell's solution, ``ctdem.analysis.elastic_disc``).  This prints the closed
form's band/rest ratio against the load's width b for each diameter, the width at which it
equals each given reference ratio, and for each sim.h5 given the ratio of its rising branch
(median over 0.3-0.9 P_max) and at the peak, with the width of elastic load that gives the
same ratio.

    python benchmarks/energy_split.py results/paper/ct/D50_a000_s0/sim.h5 ... \
        --diameters-mm 50 150 --reference 50:1.5 150:0.833
"""

from __future__ import annotations

import argparse
import json
import math

import h5py
import numpy as np

from ctdem.analysis.elastic_disc import band_energy_split

WIDTHS_MM = (0.5, 1.0, 2.0, 2.5, 3.0, 5.0, 10.0)
TERMS = ("elastic_normal", "elastic_shear", "friction", "kinetic", "damping",
         "removed_tensile", "removed_shear", "untracked")


def ratio_at(diameter_mm, band_mm, width_mm):
    """Closed-form band / rest energy ratio of a disc loaded over chords ``width_mm``."""
    return band_energy_split(width_mm / diameter_mm, band_mm / diameter_mm)["ratio"]


def equivalent_width_mm(diameter_mm, band_mm, ratio, low=0.05, high=None):
    """The load width whose elastic split gives ``ratio`` (bisection on log b; NaN outside)."""
    high = high or 0.9 * diameter_mm
    f_low = ratio_at(diameter_mm, band_mm, low) - ratio
    f_high = ratio_at(diameter_mm, band_mm, high) - ratio
    if f_low * f_high > 0:
        return math.nan
    for _ in range(40):
        mid = math.sqrt(low * high)
        f_mid = ratio_at(diameter_mm, band_mm, mid) - ratio
        if f_mid * f_low > 0:
            low, f_low = mid, f_mid
        else:
            high = mid
        if high / low < 1.001:
            break
    return math.sqrt(low * high)


def run_ratios(path):
    """Diameter, loading, band width and the band / rest ratios of one sim.h5."""
    with h5py.File(path, "r") as h5:
        series = h5["series"]
        force = series["P"][:]
        band = sum(series[f"energy_band/{t}"][:] for t in TERMS if f"energy_band/{t}" in series)
        rest = sum(series[f"energy_rest/{t}"][:] for t in TERMS if f"energy_rest/{t}" in series)
        band_mm = json.loads(h5.attrs["parameters"])["dem"]["band_width_mm"]
        diameter_mm = 1e3 * float(h5.attrs["diameter_m"])
        loading = str(h5.attrs["loading_kind"])
    peak = int(np.argmax(force))
    rising = [i for i in range(peak + 1) if 0.3 <= force[i] / force[peak] <= 0.9 and rest[i] > 0]
    return {"diameter_mm": diameter_mm, "loading": loading, "band_mm": float(band_mm),
            "rising": float(np.median(band[rising] / rest[rising])) if rising else math.nan,
            "peak": float(band[peak] / rest[peak])}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sims", nargs="*", help="sim.h5 files")
    parser.add_argument("--diameters-mm", type=float, nargs="+", default=[50.0, 150.0])
    parser.add_argument("--band-mm", type=float, default=4.0)
    parser.add_argument("--reference", nargs="*", default=[],
                        help="D_mm:ratio pairs (a paper's absorbed / released at the peak)")
    args = parser.parse_args(argv)

    widths = [*WIDTHS_MM, "D/4"]
    print(f"Closed form, band {args.band_mm:g} mm: absorbed / released against the load width b")
    print("| D (mm) | " + " | ".join(f"b = {w}" + ("" if w == "D/4" else " mm")
                                     for w in widths) + " |")
    print("|---" * (len(widths) + 1) + "|")
    for d in args.diameters_mm:
        cells = [ratio_at(d, args.band_mm, d / 4 if w == "D/4" else w) for w in widths]
        print(f"| {d:g} | " + " | ".join(f"{c:.3f}" for c in cells) + " |")
    for pair in args.reference:
        d, value = (float(v) for v in pair.split(":"))
        b = equivalent_width_mm(d, args.band_mm, value)
        print(f"reference D = {d:g} mm, ratio {value:g}: the elastic split of a load over "
              f"b = {b:.2f} mm")
    if args.sims:
        print("\n| sim | D (mm) | loading | rising branch | peak | closed form, b = D/4 | "
              "equivalent b, rising (mm) |")
        print("|---|---|---|---|---|---|---|")
    for path in args.sims:
        r = run_ratios(path)
        quarter = ratio_at(r["diameter_mm"], r["band_mm"], r["diameter_mm"] / 4)
        b = equivalent_width_mm(r["diameter_mm"], r["band_mm"], r["rising"])
        print(f"| {path} | {r['diameter_mm']:g} | {r['loading']} | {r['rising']:.3f} | "
              f"{r['peak']:.3f} | {quarter:.3f} | {b:.2f} |")


if __name__ == "__main__":
    main()
