"""Contact detection: the time of one full pair search (``find_pairs``) on real specimens.

The solver rebuilds its interaction list whenever a particle has moved half the skin; on a
polydisperse disc that is often after the peak, when fragments move.  For each specimen the
pairs within the skin (``rebuild``: factor 1, pad = skin) and within the bond tolerance
(``bonds``: factor 1.1, pad 0) are searched ``--repeat`` times after a warm-up; the median
wall time is reported, and with ``--against OLD_SRC`` that of the old code (the folder holding
the old ``ctdem`` package; each code in its own process, the new first) and whether both found
exactly the same pairs (a hash of the pair arrays).

    python benchmarks/contact_detection.py SPECIMEN.h5 ... [--config config/paper.yaml]
        [--repeat 5] [--against OLD_SRC]
"""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CHILD = r"""
import hashlib, json, sys, time
import numpy as np
import yaml
from ctdem.config import validate_config
from ctdem.dem.scene import load_specimen
from ctdem.dem._kernels_contacts import find_pairs
path, config, repeat = sys.argv[1], sys.argv[2], int(sys.argv[3])
# only the material section: the old code's schema may lack keys the config has now
material = (yaml.safe_load(open(config)) or {}).get("material", {})
scene = load_specimen(path, validate_config({"material": material})["material"])
skin = 0.2 * float(np.mean(scene.r[scene.kind < 2]))
out = {"particles": int(scene.n), "r_min_mm": 1e3 * float(scene.r.min()),
       "r_max_mm": 1e3 * float(scene.r[scene.kind < 2].max())}
for name, factor, pad in (("rebuild", 1.0, skin), ("bonds", 1.1, 0.0)):
    args = (scene.x, scene.y, scene.r, scene.kind, scene.cluster, factor, pad)
    i, j = find_pairs(*args)  # compile or load the cache
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        find_pairs(*args)
        times.append(time.perf_counter() - start)
    out[name] = {"s": sorted(times)[len(times) // 2], "pairs": int(i.size),
                 "sha256": hashlib.sha256(i.tobytes() + j.tobytes()).hexdigest()}
print(json.dumps(out))
"""


def measure(src, specimen, config, repeat):
    """One child process of the code in ``src``: its figures as a dict."""
    env = dict(os.environ, PYTHONPATH=str(src))
    done = subprocess.run([sys.executable, "-c", CHILD, str(specimen), str(config), str(repeat)],
                          capture_output=True, text=True, env=env, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("specimens", nargs="+", type=Path)
    parser.add_argument("--config", type=Path, default=ROOT / "config" / "paper.yaml")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--against", type=Path, default=None)
    args = parser.parse_args(argv)
    print("| specimen | particles | radii (mm) | search | pairs | new (s) | old (s) | old/new "
          "| same pairs |")
    print("|---|---|---|---|---|---|---|---|---|")
    for specimen in args.specimens:
        new = measure(ROOT / "src", specimen, args.config, args.repeat)
        old = measure(args.against, specimen, args.config, args.repeat) if args.against else None
        for name in ("rebuild", "bonds"):
            o = old[name] if old else None
            print(f"| {specimen.stem} | {new['particles']} | {new['r_min_mm']:.3g}-"
                  f"{new['r_max_mm']:.3g} | {name} | {new[name]['pairs']} | "
                  f"{new[name]['s']:.4f} | {o['s']:.4f} | {o['s'] / new[name]['s']:.1f} | "
                  f"{o['sha256'] == new[name]['sha256']} |" if o else
                  f"| {specimen.stem} | {new['particles']} | | {name} | {new[name]['pairs']} | "
                  f"{new[name]['s']:.4f} | | | |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
