"""Speed of ``segment.method: trained`` on a 2000 x 2000 slice: training and prediction.

A textured phantom (``ctdem phantom --aggregates textured``) of 200 x 200 mm at 0.1 mm, strokes
drawn from its truth (:func:`ctdem.segment.phantom_strokes.strokes_from_truth`), the default
``segment`` configuration.  Times, in seconds of wall clock: the features and the forest's
fit (``train``), the features and the prediction of every pixel (``predict``), ctdem's
cleaning (``clean``), and their sum (the target is under 60 s on 2 cores).  The phantom
itself is not timed.  Prints one line of figures and the IoUs against the truth.

    NUMBA_NUM_THREADS=1 PYTHONPATH=src python benchmarks/segment_trained_speed.py
"""

import argparse
import os
import platform
import time

from ctdem.formats.labels import UNLABELLED
from ctdem.segment.classmap import segment_class_map
from ctdem.segment.phantom import make_phantom
from ctdem.segment.phantom_strokes import strokes_from_truth
from ctdem.segment.segmentation import default_parameters
from ctdem.segment.trained import predict, train


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size-px", type=int, default=2000)
    parser.add_argument("--pixel-size-mm", type=float, default=0.1)
    args = parser.parse_args()
    size_mm = args.size_px * args.pixel_size_mm
    ph = make_phantom(size_mm=(size_mm, size_mm), pixel_size_mm=args.pixel_size_mm, seed=3,
                      aggregates="textured")
    strokes = strokes_from_truth(ph.phase, seed=0)
    params = default_parameters()
    times = {}
    start = time.perf_counter()
    model = train(ph.image, strokes, args.pixel_size_mm, params["trained"])
    times["train"] = time.perf_counter() - start
    start = time.perf_counter()
    classes = predict(model, ph.image, args.pixel_size_mm)
    times["predict"] = time.perf_counter() - start
    start = time.perf_counter()
    seg = segment_class_map(ph.image, classes, args.pixel_size_mm, params, method="trained")
    times["clean"] = time.perf_counter() - start
    iou = {name: float(((seg.phase == k) & (ph.phase == k)).sum()
                       / max(((seg.phase == k) | (ph.phase == k)).sum(), 1))
           for name, k in (("void", 0), ("matrix", 1), ("aggregate", 2))}
    print(f"{args.size_px} x {args.size_px} px, {platform.processor() or platform.machine()}, "
          f"os.cpu_count {os.cpu_count()}, NUMBA_NUM_THREADS "
          f"{os.environ.get('NUMBA_NUM_THREADS', '-')}")
    print(f"stroke share {(strokes != UNLABELLED).mean():.4f}; "
          + ", ".join(f"{k} {v:.1f} s" for k, v in times.items())
          + f"; total {sum(times.values()):.1f} s")
    print("IoU " + ", ".join(f"{k} {v:.3f}" for k, v in iou.items())
          + f"; {seg.n_aggregates} grains found, {ph.n_aggregates} in the truth")


if __name__ == "__main__":
    main()
