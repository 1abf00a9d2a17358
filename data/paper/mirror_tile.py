"""Build the demonstration 150 mm slice of config/paper.yaml from the sample slice.

The paper's CT series cuts D = 150 mm and D = 50 mm discs from one slice of a 150 mm
cylinder; the bundled sample (data/sample/mortier_2d.pgm) is 50 x 60 mm at its assumed
0.2 mm per pixel.  This script takes the sample's radial brightness trend (beam hardening)
out first, as ctdem's segmentation fits it with config/config.yaml (a trend centred on one
tile would not fit the tiled slice), then mirrors the corrected slice 4 times across and 3
times down (every other copy flipped, so grains run on across the seams instead of being
cut), giving a 1000 x 900 pixel slice, 200 x 180 mm: room for a 150 mm disc and its
loading.  It is a demonstration of scale, not a new meso-structure: the grains repeat with
the period of the sample, and the report's Inputs page says so.

Run from the repository root: ``python data/paper/mirror_tile.py`` (rewrites
data/paper/mortier_2d_mirror_4x3.png, bit for bit the committed file).
"""

from pathlib import Path

import numpy as np
from skimage import io

from ctdem.config import load_config
from ctdem.segment.segmentation import segment_image

HERE = Path(__file__).resolve().parent
SOURCE = HERE.parent / "sample" / "mortier_2d.pgm"
PIXEL_SIZE_MM = 0.2
CONFIG = HERE.parent.parent / "config" / "config.yaml"
OUTPUT = HERE / "mortier_2d_mirror_4x3.png"
#: copies across (columns) and down (rows)
ACROSS, DOWN = 4, 3


def mirror_tile(image: np.ndarray, across: int, down: int) -> np.ndarray:
    """``image`` repeated ``across`` x ``down`` times, every other copy mirrored.

    Examples
    --------
    >>> mirror_tile(np.array([[1, 2]]), 3, 2).tolist()
    [[1, 2, 2, 1, 1, 2], [1, 2, 2, 1, 1, 2]]
    """
    row = np.concatenate([image if k % 2 == 0 else image[:, ::-1] for k in range(across)],
                         axis=1)
    return np.concatenate([row if k % 2 == 0 else row[::-1, :] for k in range(down)], axis=0)


def without_bias(image: np.ndarray) -> np.ndarray:
    """``image`` less the brightness trend ctdem's segmentation fits on its matrix (uint8)."""
    seg = segment_image(image, PIXEL_SIZE_MM, load_config(CONFIG)["segment"], str(SOURCE))
    return np.clip(np.rint(image - seg.bias), 0, 255).astype(np.uint8)


if __name__ == "__main__":
    flat = without_bias(io.imread(SOURCE).astype(np.float64))
    io.imsave(OUTPUT, mirror_tile(flat, ACROSS, DOWN), check_contrast=False)
    print(f"wrote {OUTPUT.relative_to(Path.cwd())}")
