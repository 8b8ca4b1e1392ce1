"""atomic_output_dir: an output folder is written whole, or left exactly as it was."""

import os

import pytest

from drake_walk.common.errors import InputError
from drake_walk.runs.output_folder import MARKER_NAME, atomic_output_dir


def _snapshot(folder):
    """Every file and folder under `folder` (hidden ones too), with file bytes."""
    tree = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs:
            tree[os.path.relpath(os.path.join(root, name), folder) + "/"] = None
        for name in files:
            path = os.path.join(root, name)
            with open(path, "rb") as f:
                tree[os.path.relpath(path, folder)] = f.read()
    return tree


class Boom(RuntimeError):
    pass


def _earlier_output(tmp_path):
    """An output folder as an earlier run left it."""
    out = tmp_path / "out"
    with atomic_output_dir(out) as staging:
        (staging / "old.txt").write_text("earlier run")
        (staging / "sub").mkdir()
        (staging / "sub" / "data.bin").write_bytes(b"\x00\x01")
    return out


def test_writes_a_new_folder_with_the_marker(tmp_path):
    out = tmp_path / "new" / "out"
    with atomic_output_dir(out) as staging:
        assert staging.parent == out.parent  # same file system: the rename is atomic
        assert not out.exists()  # nothing appears before the body returns
        (staging / "a.txt").write_text("hello")
    assert (out / "a.txt").read_text() == "hello"
    assert (out / MARKER_NAME).is_file()
    assert sorted(p.name for p in out.parent.iterdir()) == ["out"]  # no staging left


def test_a_failure_creates_nothing(tmp_path):
    before = _snapshot(tmp_path)
    with pytest.raises(Boom):
        with atomic_output_dir(tmp_path / "out") as staging:
            (staging / "half.txt").write_text("half written")
            raise Boom()
    assert _snapshot(tmp_path) == before


def test_a_failure_leaves_an_earlier_output_untouched(tmp_path):
    out = _earlier_output(tmp_path)
    before = _snapshot(tmp_path)
    with pytest.raises(Boom):
        with atomic_output_dir(out) as staging:
            (staging / "new.txt").write_text("new")
            raise Boom()
    assert _snapshot(tmp_path) == before


def test_an_interrupt_leaves_an_earlier_output_untouched(tmp_path):
    out = _earlier_output(tmp_path)
    before = _snapshot(tmp_path)
    with pytest.raises(KeyboardInterrupt):
        with atomic_output_dir(out):
            raise KeyboardInterrupt()
    assert _snapshot(tmp_path) == before


def test_replaces_an_earlier_output_whole(tmp_path):
    out = _earlier_output(tmp_path)
    with atomic_output_dir(out) as staging:
        (staging / "new.txt").write_text("second run")
    assert sorted(p.name for p in out.iterdir()) == sorted([MARKER_NAME, "new.txt"])
    assert (out / "new.txt").read_text() == "second run"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no backup left


def test_an_empty_existing_folder_is_used(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    with atomic_output_dir(out) as staging:
        (staging / "a.txt").write_text("x")
    assert (out / "a.txt").is_file()


def test_refuses_a_non_empty_folder_it_did_not_write(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    before = _snapshot(tmp_path)
    with pytest.raises(InputError, match="not written by drake-walk"):
        with atomic_output_dir(out):
            pytest.fail("the body must not run")
    assert _snapshot(tmp_path) == before


def test_refuses_a_file(tmp_path):
    out = tmp_path / "notes.txt"
    out.write_text("precious")
    before = _snapshot(tmp_path)
    with pytest.raises(InputError, match="existing file"):
        with atomic_output_dir(out):
            pytest.fail("the body must not run")
    assert _snapshot(tmp_path) == before


def test_the_output_folder_is_readable_by_others(tmp_path):
    with atomic_output_dir(tmp_path / "out"):
        pass
    assert (tmp_path / "out").stat().st_mode & 0o755 == 0o755
