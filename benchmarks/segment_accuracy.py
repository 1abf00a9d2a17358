"""Accuracy of ctdem segment on phantoms: IoU per phase and aggregate count against the truth.

One 50 x 50 mm phantom per row (seed 11) at 0.1 and 0.2 mm pixels, default segment settings,
one artefact pushed beyond the phantom's default each row.  Prints a Markdown table.

    python benchmarks/segment_accuracy.py
"""

from __future__ import annotations

import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_VOID
from ctdem.segment.phantom import make_phantom
from ctdem.segment.segmentation import segment_image

CASES = [
    ("defaults (noise 0.035, blur 0.8 px, radial bias 0.12, rings 0.03)", {}),
    ("noise 0.06", {"noise": 0.06}),
    ("noise 0.08", {"noise": 0.08}),
    ("blur 1.3 px", {"blur_px": 1.3}),
    ("radial bias 0.25", {"bias": 0.25}),
    ("planar bias 0.2", {"bias": 0.2, "bias_kind": "planar"}),
    ("rings 0.06", {"rings": 0.06}),
    ("disc in air", {"disc": True}),
]


def iou(a, b):
    return (a & b).sum() / max((a | b).sum(), 1)


def main():
    print("| phantom | pixel (mm) | IoU void | IoU matrix | IoU aggregate "
          "| aggregates found / true |")
    print("|---|---|---|---|---|---|")
    for name, kwargs in CASES:
        for pixel in (0.1, 0.2):
            ph = make_phantom(size_mm=(50.0, 50.0), pixel_size_mm=pixel, seed=11, **kwargs)
            seg = segment_image(ph.image, pixel)
            scores = [iou(seg.phase == k, ph.phase == k)
                      for k in (PHASE_VOID, PHASE_MATRIX, PHASE_AGGREGATE)]
            print(f"| {name} | {pixel} | " + " | ".join(f"{s:.3f}" for s in scores)
                  + f" | {seg.n_aggregates} / {ph.n_aggregates} |")
    return 0


if __name__ == "__main__":
    np.seterr(all="ignore")
    raise SystemExit(main())
