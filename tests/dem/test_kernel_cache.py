"""The solver's Numba cache is dropped when any kernel source changes."""

from ctdem.dem import _kernel_cache


def _package(tmp_path):
    for name in ("_kernels_a", "_kernels_b"):
        (tmp_path / f"{name}.py").write_text(f"# {name}\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    return cache


def test_an_edit_of_one_kernel_file_drops_the_cache_of_all(tmp_path):
    cache = _package(tmp_path)
    mods = ("_kernels_a", "_kernels_b")
    assert _kernel_cache.drop_stale(tmp_path, mods)  # first stamp
    cached = [cache / "_kernels_a.advance-10.py311.nbi", cache / "_kernels_b.law-3.py311.1.nbc"]
    for path in cached:
        path.write_text("x")
    other = cache / "scene.cpython-311.pyc"
    other.write_text("x")
    assert not _kernel_cache.drop_stale(tmp_path, mods)  # unchanged: the cache stays
    assert all(p.exists() for p in cached)
    (tmp_path / "_kernels_b.py").write_text("# _kernels_b, the law edited\n")
    assert _kernel_cache.drop_stale(tmp_path, mods)
    assert not any(p.exists() for p in cached)  # the untouched module's cache went too
    assert other.exists()


def test_an_edit_of_a_shared_codes_file_drops_the_cache(tmp_path):
    cache = _package(tmp_path)
    mods = ("_kernels_a", "_kernels_b")
    codes = tmp_path / "codes.py"
    codes.write_text("KIND_TOP = 2\n")
    assert _kernel_cache.drop_stale(tmp_path, mods, shared=(codes,))  # first stamp
    cached = cache / "_kernels_a.advance-10.py311.nbi"
    cached.write_text("x")
    assert not _kernel_cache.drop_stale(tmp_path, mods, shared=(codes,))
    codes.write_text("KIND_TOP = 4\n")
    assert _kernel_cache.drop_stale(tmp_path, mods, shared=(codes,))
    assert not cached.exists()


def test_the_shipped_codes_are_watched():
    assert any(path.name == "codes.py" and path.parent.name == "ctdem" and path.is_file()
               for path in _kernel_cache.SHARED)


def test_the_shipped_kernels_have_a_current_stamp():
    # importing ctdem.dem stamped the cache with the present sources
    assert not _kernel_cache.drop_stale()
