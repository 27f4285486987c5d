"""Atomic writes and the period check of the base layer."""

import pytest

from drake_manip._checks import MIN_PERIOD, check_period, check_sampling_period
from drake_manip._files import atomic_path, atomic_write_bytes, atomic_write_text


def test_atomic_write_replaces_whole_file(tmp_path):
    target = tmp_path / "summary.json"
    target.write_text("old")
    atomic_write_text(target, "new")
    assert target.read_text() == "new"
    atomic_write_bytes(target, b"\x00\x01")
    assert target.read_bytes() == b"\x00\x01"
    assert [p.name for p in tmp_path.iterdir()] == ["summary.json"]


def test_interrupted_write_leaves_target_untouched(tmp_path):
    target = tmp_path / "response.png"
    target.write_text("complete")
    with pytest.raises(KeyboardInterrupt):
        with atomic_path(target) as tmp:
            assert tmp.suffix == ".png" and tmp.parent == tmp_path
            tmp.write_text("half")
            raise KeyboardInterrupt
    assert target.read_text() == "complete"
    assert [p.name for p in tmp_path.iterdir()] == ["response.png"]


def test_period_below_resolution_is_refused():
    assert check_period("delay", 2e-6) == 2e-6
    with pytest.raises(ValueError, match=r"delay must be at least 1e-06 s, got 1e-300"):
        check_period("delay", 1e-300)
    with pytest.raises(ValueError, match="sampling_period"):
        check_sampling_period(MIN_PERIOD / 2)
    with pytest.raises(ValueError, match="log_period must be positive"):
        check_period("log_period", 0.0)
