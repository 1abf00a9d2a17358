"""ctdem.formats.outputs: an output that is an input, or cannot be written, is refused first."""

import os

import pytest

from ctdem.errors import InputError
from ctdem.formats.outputs import claim_outputs


def test_an_output_equal_to_an_input_is_refused(tmp_path):
    source = tmp_path / "img.pgm"
    source.write_bytes(b"P5 1 1 255 \x00")
    for alias in (source, tmp_path / "." / "img.pgm", tmp_path / "sub" / ".." / "img.pgm"):
        (tmp_path / "sub").mkdir(exist_ok=True)
        with pytest.raises(InputError, match="-o: is the input"):
            claim_outputs([source], {"-o": alias})
    assert source.read_bytes() == b"P5 1 1 255 \x00"


def test_a_hard_link_to_the_input_is_the_same_file(tmp_path):
    source = tmp_path / "a.h5"
    source.write_bytes(b"x")
    os.link(source, tmp_path / "b.h5")
    with pytest.raises(InputError, match="is the input"):
        claim_outputs([source], {"-o": tmp_path / "b.h5"})


def test_two_outputs_on_one_path_are_refused(tmp_path):
    with pytest.raises(InputError, match="--report: is also the output of -o"):
        claim_outputs([], {"-o": tmp_path / "x.h5", "--report": tmp_path / "x.h5"})


def test_a_folder_or_a_file_in_the_way_is_refused(tmp_path):
    with pytest.raises(InputError, match="is an existing folder"):
        claim_outputs([], {"-o": tmp_path})
    (tmp_path / "f").write_text("")
    with pytest.raises(InputError, match="is a file, not a folder"):
        claim_outputs([], {"-o": tmp_path / "f" / "out.h5"})


def test_a_read_only_folder_is_refused_even_for_root(tmp_path, monkeypatch):
    import tempfile

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "TemporaryFile", refuse)
    with pytest.raises(InputError, match=r"cannot write in .* \(Permission denied\)"):
        claim_outputs([], {"-o": tmp_path / "out.h5"})


def test_new_folders_and_none_entries_pass(tmp_path):
    claim_outputs([None, tmp_path / "in.h5"], {"-o": tmp_path / "new" / "deep" / "out.h5",
                                              "--figure": None})
    assert not (tmp_path / "new").exists()  # nothing is created by the check


def test_an_output_folder_must_be_a_folder(tmp_path):
    (tmp_path / "f").write_text("")
    with pytest.raises(InputError, match="f: -o: is a file, not a folder"):
        claim_outputs([], {}, folders={"-o": tmp_path / "f"})
    claim_outputs([], {}, folders={"-o": tmp_path / "new"})
    claim_outputs([], {}, folders={"-o": tmp_path})
