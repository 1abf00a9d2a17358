"""The report's monospaced tables fit the page: ``frame_lines`` splits wide tables into
column blocks, each led by the rows' key, and keeps small numbers visible."""

import numpy as np
import pandas as pd

from ctdem.report.pdf import LINE_CHARS, frame_lines


def test_a_wide_table_splits_into_blocks_that_fit_and_keep_every_column():
    names = [f"D45_a{a:03d}_s0" for a in range(0, 180, 60)]
    frame = pd.DataFrame({"specimen": names,
                          "stop_reason": ["CMOD past 1 per mille of D after the peak"] * 3,
                          "dt_s": [9.171e-8, 8.945e-8, 9.0e-8]})
    for k in range(12):
        frame[f"quantity_{k}"] = np.arange(3) * 1234.5678 + k
    lines = frame_lines(frame)
    assert max(len(line) for line in lines) <= LINE_CHARS
    blocks = "\n".join(lines).split("\n\n")
    assert len(blocks) > 1
    headers = [block.splitlines()[0].split() for block in blocks]
    assert all(header[0] == "specimen" for header in headers)
    assert [c for header in headers for c in header[1:]] == list(frame.columns[1:])
    for block in blocks:  # every block has every row, in order
        rows = block.splitlines()[1:]
        assert [row.split()[0] for row in rows] == names
    assert any("9.171e-08" in line for line in lines)  # not 0.0


def test_a_narrow_table_is_one_block():
    frame = pd.DataFrame({"setting": ["reference", "default"], "speedup": [1.0, 5.99]})
    lines = frame_lines(frame)
    assert len(lines) == 3 and "" not in lines
    assert lines[0].split() == ["setting", "speedup"]
