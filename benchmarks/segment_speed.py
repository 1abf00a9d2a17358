"""Speed of ctdem segment on a 2000 x 2000 16-bit slice (target: under 15 s on 2 cores).

Writes a phantom (0.03 mm pixels, 60 x 60 mm, uint16 TIFF) once, then times
``ctdem.segment.run`` (read, segment, overlay, CSVs, phases.h5) and ``segment_image`` alone,
several runs each, and prints the medians and the per-step times of the last run.

    python benchmarks/segment_speed.py [--runs 3] [--size 2000]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from ctdem import segment
from ctdem.codes import PHASE_AGGREGATE
from ctdem.errors import InputError
from ctdem.formats.image import read_image
from ctdem.segment.phantom import make_phantom, write_phantom
from ctdem.segment.segmentation import segment_image


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--size", type=int, default=2000, help="pixels per side")
    args = parser.parse_args()
    pixel_mm = 60.0 / args.size
    work = Path(tempfile.mkdtemp(prefix="ctdem-bench-"))
    image_path = work / "slice.tif"
    start = time.perf_counter()
    phantom = make_phantom(size_mm=(60.0, 60.0), pixel_size_mm=pixel_mm, seed=0, supersample=1)
    write_phantom(phantom, image_path, work / "truth.h5", dtype="uint16")
    elapsed = time.perf_counter() - start
    print(f"phantom {args.size} x {args.size} uint16 written in {elapsed:.1f} s")
    image, _ = read_image(image_path)
    try:  # imports and first-call costs out of the timing
        segment_image(image[:600, :600], pixel_mm)
    except InputError:
        pass
    full, core = [], []
    for k in range(args.runs):
        start = time.perf_counter()
        seg = segment.run(image_path, work / f"phases_{k}.h5", None)
        full.append(time.perf_counter() - start)
        start = time.perf_counter()
        segment_image(image, pixel_mm)
        core.append(time.perf_counter() - start)
    agg, truth = seg.phase == PHASE_AGGREGATE, phantom.phase == PHASE_AGGREGATE
    agg_iou = (agg & truth).sum() / (agg | truth).sum()
    print(f"segment.run (read + segment + overlay + CSVs + h5): median "
          f"{statistics.median(full):.2f} s of {args.runs} runs {[round(t, 2) for t in full]}")
    print(f"segment_image alone: median {statistics.median(core):.2f} s "
          f"{[round(t, 2) for t in core]}")
    print("steps of the last segment.run (s):",
          {k: round(v, 2) for k, v in seg.timings_s.items()})
    print(f"aggregates {seg.n_aggregates} (truth {phantom.n_aggregates}), aggregate IoU "
          f"{agg_iou:.3f}")
    return 0 if statistics.median(full) < 15.0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
