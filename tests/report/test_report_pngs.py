"""The report's PNGs: a forked writer gives the files the serial one does, and says when it fails."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from ctdem.report import pngs  # noqa: E402


def _figures():
    out = []
    for k in range(3):
        fig, ax = plt.subplots(figsize=(3, 2))
        ax.plot([0, 1, 2], [0, k, 2 * k])
        out.append((f"f{k}", fig, "caption"))
    return out


def test_the_forked_writer_writes_the_bytes_the_serial_one_does(tmp_path, monkeypatch):
    figures = _figures()
    forked = [tmp_path / f"fork_{name}.png" for name, _, _ in figures]
    writer = pngs.PngWriter(figures, forked, 50)
    if writer._process is None:
        pytest.skip("no fork or a single CPU here: only the serial path runs")
    writer.finish()
    monkeypatch.setattr(pngs, "_free_cpus", lambda: 1)
    serial = [tmp_path / f"serial_{name}.png" for name, _, _ in figures]
    writer = pngs.PngWriter(figures, serial, 50)
    assert writer._process is None
    writer.finish()
    for a, b in zip(forked, serial):
        assert a.read_bytes() == b.read_bytes() and a.stat().st_size > 0
    for _, fig, _ in figures:
        plt.close(fig)


def test_a_failing_child_is_an_error_in_the_parent(tmp_path):
    figures = _figures()
    paths = [tmp_path / f"{name}.png" for name, _, _ in figures]
    (paths[1] / "occupied").mkdir(parents=True)  # a PNG cannot replace a full directory
    writer = pngs.PngWriter(figures, paths, 50)
    with pytest.raises((RuntimeError, OSError)):
        writer.finish()
    assert paths[1].is_dir() and not paths[2].exists()
    for _, fig, _ in figures:
        plt.close(fig)
