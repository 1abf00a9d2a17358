"""Reading HDF5 files back in tests: every dataset of a file, for bit-for-bit comparisons."""

import h5py


def datasets(path) -> dict:
    """Every dataset of an HDF5 file by its path (attributes left out: wall and creation
    times differ between runs that are otherwise bit for bit the same)."""
    out = {}
    with h5py.File(path) as h5:
        h5.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                      if isinstance(obj, h5py.Dataset) else None)
    return out
