"""Local against full neighbour-list updates, from a checkpoint of a large run.

A rattling fine under a loader moves half the skin every few dozen steps, and each time the
whole disc's pairs were searched again (about 1 s at 170k polydisperse spheres).  From a
checkpoint of such a run this continues ``--steps`` steps twice, each in its own process on
a copy of the checkpoint: with the local update of the solver (``ctdem.dem.state``, scenes
from ``LOCAL_UPDATE_MIN_PARTICLES`` up) and with a full search at every update.  It prints
the wall time, steps per second, the full searches and local updates, and how far apart the
two end states are (the automatic dt is re-estimated at each update, and the two update at
other steps, so they follow other round-off paths).

    python benchmarks/list_update.py SPECIMEN.h5 SIM.ckpt.h5 [--steps 2000] [--threads 2]
"""

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

CHILD = r"""
import json, sys, time
import numba, numpy as np
from ctdem.config import validate_config
from ctdem.dem.checkpoint import read_checkpoint_extra
from ctdem.dem.driver import run_scene
from ctdem.dem.scene import load_specimen
spec, ckpt, steps, threads, mode = sys.argv[1:6]
extra = read_checkpoint_extra(ckpt)
params = json.loads(extra["parameters"])
config = validate_config({"dem": params["dem"], "material": params["material"]})
numba.set_num_threads(int(threads))
scene = load_specimen(spec, config["material"])
import h5py
with h5py.File(ckpt, "r") as h5:
    start = int(h5["isc"][0])
held = {}
def prepared(state, cfg):
    if mode == "full":
        state.local_min = float("inf")
    held["state"] = state
t0 = time.perf_counter()
sim = ckpt.replace(".ckpt.h5", ".h5")
run_scene(scene, config, sim, resume=True, inputs=[spec], stop_at_step=start + int(steps),
          prepared=prepared)
wall = time.perf_counter() - t0
s = held["state"]
np.save(ckpt + ".x.npy", np.stack([s.p["x"], s.p["y"]]))
print(json.dumps({"mode": mode, "start": start, "steps": s.step - start, "wall_s": wall,
                  "full": s.n_rebuilds, "local": s.n_local_updates}))
"""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("specimen")
    parser.add_argument("checkpoint")
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args(argv)

    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for mode in ("local", "full"):
            ckpt = Path(tmp) / mode / "sim.ckpt.h5"
            ckpt.parent.mkdir()
            shutil.copy(args.checkpoint, ckpt)
            out = subprocess.run([sys.executable, "-c", CHILD, args.specimen, str(ckpt),
                                  str(args.steps), str(args.threads), mode],
                                 check=True, capture_output=True, text=True).stdout
            results[mode] = json.loads(out.strip().splitlines()[-1])
            results[mode]["xy"] = np.load(str(ckpt) + ".x.npy")
    print("| update | from step | steps | wall (s) | steps/s | full searches | local updates |")
    print("|---|---|---|---|---|---|---|")
    for mode, r in results.items():
        print(f"| {mode} | {r['start']} | {r['steps']} | {r['wall_s']:.1f} | "
              f"{r['steps'] / r['wall_s']:.1f} | {r['full']} | {r['local']} |")
    apart = np.abs(results["local"]["xy"] - results["full"]["xy"]).max()
    print(f"\nlocal / full speed: {results['full']['wall_s'] / results['local']['wall_s']:.2f}x; "
          f"largest difference of a particle's position at the end: {apart:.3g} m")


if __name__ == "__main__":
    main()
