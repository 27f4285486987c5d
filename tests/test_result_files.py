# Tests of the result files: signal names that cannot escape the folder, atomic writes, load_npz refusals.
"""SimulationResult files.

A signal name becomes a file name only after it is checked; ``save_npz`` and ``save_csv`` leave
either the whole new file or the old one; ``load_npz`` refuses every file that is not a whole,
consistent result with one ValueError naming the file.
"""

import io
import zipfile

import numpy as np
import pytest
from pydrake.systems.primitives import ConstantVectorSource

from drake_manip.loops.results import Signal, SimulationResult, check_signal_name
from drake_manip.loops.simulation import LoopBuilder


def _result(name="state"):
    s = Signal(np.array([0.0, 0.5, 1.0]), np.array([[1.0, 2.0], [3.0, -4.0], [5.0, 0.25]]), ("q", "v"))
    return SimulationResult({name: s}, final_time=1.0, saturation={"x_actuator": 0.25})


def _files(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


ESCAPING = ["../escaped", "/tmp/absolute", "a/../../b", "..", ".", "a\\b", "a//b", "a/", "", ".hidden",
            "c:/x", "x\0y"]


@pytest.mark.parametrize("name", ESCAPING)
def test_save_csv_refuses_a_name_that_leaves_the_folder_and_writes_nothing(tmp_path, name):
    out = tmp_path / "run" / "csv"
    with pytest.raises(ValueError, match="signal name"):
        _result(name).save_csv(out)
    assert _files(tmp_path) == []  # not even the folder


@pytest.mark.parametrize("name", ESCAPING)
def test_save_npz_refuses_the_same_names(tmp_path, name):
    with pytest.raises(ValueError, match="signal name"):
        _result(name).save_npz(tmp_path / "run.npz")
    assert not (tmp_path / "run.npz").exists()


@pytest.mark.parametrize("name", ESCAPING)
def test_a_log_is_refused_the_same_names(name):
    lb = LoopBuilder("loop")
    src = lb.add("src", ConstantVectorSource(np.zeros(1)))
    with pytest.raises(ValueError, match="signal name"):
        lb.log(name, src.get_output_port())


def test_plain_and_nested_names_stay_inside(tmp_path):
    assert check_signal_name("loop_disturbance") == "loop_disturbance"
    paths = _result("control/u 2.5-x").save_csv(tmp_path)
    assert paths == [tmp_path / "control" / "u 2.5-x.csv"]
    assert _files(tmp_path) == ["control", "control/u 2.5-x.csv"]


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path, monkeypatch):
    path = _result().save_npz(tmp_path / "run.npz")
    before = path.read_bytes()

    def half_then_fail(f, **arrays):
        f.write(b"PK\x03\x04 half a zip")
        raise OSError("disk full")

    monkeypatch.setattr(np, "savez_compressed", half_then_fail)
    with pytest.raises(OSError, match="disk full"):
        SimulationResult({}, final_time=2.0).save_npz(path)
    assert path.read_bytes() == before
    assert _files(tmp_path) == ["run.npz"]


def test_a_failed_csv_keeps_the_old_file(tmp_path):
    old = _result().save_csv(tmp_path)[0]
    before = old.read_text()
    bad = SimulationResult({"state": Signal(np.array([0.0]), np.array([["x"]], dtype=object), ("q",))})
    with pytest.raises(ValueError):
        bad.save_csv(tmp_path)  # float("x") fails while the row is written
    assert old.read_text() == before
    assert _files(tmp_path) == ["state.csv"]


def test_saturation_round_trips(tmp_path):
    loaded = SimulationResult.load_npz(_result().save_npz(tmp_path / "run"))
    assert loaded.saturation == {"x_actuator": 0.25}
    assert loaded.final_time == 1.0
    np.testing.assert_array_equal(loaded["state"].values, _result()["state"].values)


# ----------------------------------------------------------------------------- load_npz refusals

def _npz(path, **arrays):
    np.savez(path, **arrays)
    return path


def _good(tmp_path):
    return _result().save_npz(tmp_path / "good.npz")


def _truncated(tmp_path):
    data = _good(tmp_path).read_bytes()
    path = tmp_path / "truncated.npz"
    path.write_bytes(data[: len(data) // 2])
    return path


def _corrupted(tmp_path):
    path = tmp_path / "corrupted.npz"
    np.savez(path, **{"state/time": np.arange(200.0), "state/values": np.ones((200, 1)),
                      "state/labels": np.array(["q"]), "final_time": np.array(1.0)})
    data = bytearray(path.read_bytes())
    with zipfile.ZipFile(io.BytesIO(bytes(data))) as z:
        info = z.getinfo("state/time.npy")
    start = info.header_offset + 30 + len(info.filename) + len(info.extra) + 200
    data[start:start + 8] = b"\xff" * 8  # inside the stored array: the CRC no longer matches
    path.write_bytes(bytes(data))
    return path


def _empty(tmp_path):
    path = tmp_path / "empty.npz"
    path.write_bytes(b"")
    return path


def _text(tmp_path):
    path = tmp_path / "notes.npz"
    path.write_text("time,q\n0,1\n")
    return path


def _npy(tmp_path):
    path = tmp_path / "array.npy"
    np.save(path, np.arange(3.0))
    return path


def _foreign(tmp_path):
    return _npz(tmp_path / "foreign.npz", weights=np.ones(3), bias=np.zeros(1))


def _lengths(times, rows, labels):
    def make(tmp_path):
        return _npz(tmp_path / "lengths.npz", **{"state/time": np.arange(float(times)),
                                                 "state/values": np.ones((rows, 2)),
                                                 "state/labels": np.array(["q", "v"][:labels]),
                                                 "final_time": np.array(1.0)})
    return make


def _missing_labels(tmp_path):
    return _npz(tmp_path / "partial.npz", **{"state/time": np.arange(2.0),
                                             "state/values": np.ones((2, 1))})


def _numeric_labels(tmp_path):
    return _npz(tmp_path / "labels.npz", **{"state/time": np.arange(2.0),
                                            "state/values": np.ones((2, 1)),
                                            "state/labels": np.array([7.0])})


@pytest.mark.parametrize("make, what", [
    (_truncated, "cannot be read"),
    (_corrupted, "cannot be read"),
    (_empty, "cannot be read"),
    (_text, "cannot be read"),
    (_npy, "not a SimulationResult file: it holds one array"),
    (_foreign, r"not a SimulationResult file: it holds \['bias', 'weights'\]"),
    (_lengths(3, 2, 2), "signal 'state' has 3 times, values of shape \\(2, 2\\) and 2 labels: "
                        "they disagree in length"),
    (_lengths(2, 2, 1), "signal 'state' has 2 times, values of shape \\(2, 2\\) and 1 labels"),
    (_missing_labels, r"signal 'state' lacks \['labels'\]"),
    (_numeric_labels, "expected \\(n,\\), \\(n, m\\) and \\(m,\\) strings"),
])
def test_load_npz_names_the_file_and_what_is_wrong(tmp_path, make, what):
    path = make(tmp_path)
    with pytest.raises(ValueError, match=what) as info:
        SimulationResult.load_npz(path)
    assert str(path) in str(info.value)
    assert type(info.value) is ValueError


def test_load_npz_of_a_missing_file(tmp_path):
    with pytest.raises(ValueError, match="nothing.npz cannot be read as a SimulationResult: "
                                         "FileNotFoundError"):
        SimulationResult.load_npz(tmp_path / "nothing.npz")
