"""The CLI loses no data on odd names and bad rows (issue 9, items 1 and 2).

Output: the format follows the suffix in any case and exactly the named file is written; every
output name is checked before any work. CSV input: a header only if it is not numeric, any other
bad row an error naming the file, the line and the text; every row given is solved or an error.
The .npy / .npz behaviour is pinned too.
"""

from __future__ import annotations

import io
import json
import os
import random
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import planarik
from planarik._files import check_folder, check_writable, open_atomically, write_atomically
from planarik.cli import main
from planarik.commands._common import InputFileError, load_array

LENGTHS = "4,3.5,3,2.5,2"
Q0 = np.radians([150, 90, 80, 60, 40])
PLAN = ["plan", "--lengths", LENGTHS, "--q0-deg", "150,90,80,60,40", "--slope", "-1"]
PLAN += ["--target-x", "3", "--steps", "3"]
TARGETS = np.array([[3.0, 8.744], [1.0, 1.0], [20.0, 0.0], [-2.0, 5.0]])


def _error_line(capsys, command):
    err = capsys.readouterr().err
    assert err.startswith(f"planarik {command}: error: "), err
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


def _names(folder):
    return sorted(p.name for p in Path(folder).iterdir())


@pytest.fixture
def inputs(tmp_path):
    np.save(tmp_path / "targets.npy", TARGETS)
    np.savetxt(tmp_path / "seed.csv", Q0[None], delimiter=",")
    return tmp_path


def _batch(folder, out, targets="targets.npy", seeds="seed.csv"):
    argv = ["batch", "--lengths", LENGTHS, "--seeds", str(folder / seeds)]
    return main([*argv, "--targets", str(folder / targets), "--out", str(out)])


def _expected():
    return planarik.solve_batch([4, 3.5, 3, 2.5, 2], Q0, TARGETS)


# --- 1. output files: the named file, whatever the case of its suffix -----------------------------


@pytest.mark.parametrize("name", ["O.NPZ", "o.Npz", "o.npz"])
def test_batch_writes_exactly_the_named_file_whatever_the_suffix_case(inputs, capsys, name):
    before = _names(inputs)
    assert _batch(inputs, inputs / name) == 0
    assert _names(inputs) == sorted([*before, name])  # nothing hidden beside it
    with np.load(inputs / name) as z:
        np.testing.assert_array_equal(z["link_angles"], _expected().link_angles)
        np.testing.assert_array_equal(z["status"], _expected().status)
    assert f"of 4 targets -> {inputs / name}" in capsys.readouterr().out


@pytest.mark.parametrize("name", ["P.NPZ", "P.JSON", "P.CSV", "p.Json"])
def test_plan_writes_exactly_the_named_file_whatever_the_suffix_case(tmp_path, capsys, name):
    assert main([*PLAN, "--out", str(tmp_path / name)]) == 0
    assert _names(tmp_path) == [name]
    out = tmp_path / name
    suffix = out.suffix.lower()
    if suffix == ".npz":
        with np.load(out) as z:
            assert z["initial_link_angles"].shape == (4, 5)
    elif suffix == ".json":
        assert len(json.loads(out.read_text())["plans"]["previous"]["status"]) == 4
    else:
        lines = out.read_text().splitlines()
        assert lines[0].startswith("seeding,index,x,y,status") and len(lines) == 9


def test_plan_figure_and_animations_with_upper_case_suffixes(tmp_path, capsys):
    argv = [*PLAN, "--plot", str(tmp_path / "F.PNG"), "--animate", str(tmp_path / "A.GIF")]
    assert main(argv) == 0
    assert _names(tmp_path) == ["A_initial.GIF", "A_previous.GIF", "F.PNG"]
    assert (tmp_path / "F.PNG").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "A_initial.GIF").read_bytes()[:6] == b"GIF89a"


def _bad_outputs(tmp_path):
    (tmp_path / "dir.npz").mkdir()
    (tmp_path / "file").write_text("a file, not a folder")
    return {
        "directory": (tmp_path / "dir.npz", "is a directory"),
        "missing parent": (tmp_path / "missing" / "o.npz", "does not exist"),
        "parent is a file": (tmp_path / "file" / "o.npz", "is not a folder"),
    }


@pytest.mark.parametrize("kind", ["directory", "missing parent", "parent is a file"])
def test_batch_checks_the_output_before_reading_any_input(tmp_path, capsys, kind):
    out, message = _bad_outputs(tmp_path)[kind]
    before = _names(tmp_path)
    # The targets file does not exist either: the output name is what must be reported.
    assert _batch(tmp_path, out, targets="missing.npy") == 2
    err = _error_line(capsys, "batch")
    assert "--out" in err and message in err, err
    assert _names(tmp_path) == before


@pytest.mark.parametrize("kind", ["directory", "missing parent", "parent is a file"])
@pytest.mark.parametrize("option", ["--out", "--plot", "--animate"])
def test_plan_checks_every_output_before_any_work(tmp_path, capsys, kind, option):
    out, message = _bad_outputs(tmp_path)[kind]
    suffix = {"--out": ".npz", "--plot": ".png", "--animate": ".gif"}[option]
    out = out.with_suffix(suffix)
    if kind == "directory" and not out.exists():
        out.mkdir()
    before = _names(tmp_path)
    argv = ["plan", "--lengths", LENGTHS, "--q0-deg", "150,90,80,60,40"]
    argv += ["--waypoints", str(tmp_path / "missing.npy"), option, str(out)]
    assert main(argv) == 2
    err = _error_line(capsys, "plan")
    assert option in err and message in err, err
    assert _names(tmp_path) == before


def test_plan_checks_each_animation_file_of_both_seedings(tmp_path, capsys):
    (tmp_path / "a_previous.gif").mkdir()
    argv = ["plan", "--lengths", LENGTHS, "--q0-deg", "150,90,80,60,40"]
    argv += ["--waypoints", str(tmp_path / "missing.npy"), "--animate", str(tmp_path / "a.gif")]
    assert main(argv) == 2
    assert "a_previous.gif: is a directory" in _error_line(capsys, "plan")
    assert _names(tmp_path) == ["a_previous.gif"]


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")
def test_an_output_where_no_file_can_be_made_is_refused_before_any_work(tmp_path, capsys):
    # /proc accepts no new files, not even from root (a chmod'ed folder does not stop root).
    assert _batch(tmp_path, "/proc/planarik-out.npz", targets="missing.npy") == 2
    err = _error_line(capsys, "batch")
    assert "--out /proc/planarik-out.npz: cannot write in folder /proc" in err


@pytest.mark.skipif(
    sys.platform == "win32" or os.geteuid() == 0, reason="root writes in read-only folders"
)
def test_an_output_in_a_read_only_folder_is_refused_before_any_work(tmp_path, capsys):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        assert _batch(tmp_path, folder / "o.npz", targets="missing.npy") == 2
        assert "cannot write in folder" in _error_line(capsys, "batch")
        assert _names(folder) == []
    finally:
        folder.chmod(0o755)


@pytest.mark.parametrize("where", ["file", "file/figs", "file/a/b"])
def test_paper_checks_its_figure_folder_before_any_work(tmp_path, capsys, where):
    # Found by hand: `planarik paper --out FILE` printed every table, then a traceback (exit 1).
    (tmp_path / "file").write_text("a file, not a folder")
    assert main(["paper", "--out", str(tmp_path / where)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""  # refused before the tables
    expected = f"--out {tmp_path / where}: {tmp_path / 'file'} is not a folder"
    assert captured.err == f"planarik paper: error: {expected}\n"
    assert _names(tmp_path) == ["file"]


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")
def test_paper_refuses_a_folder_it_cannot_make_before_any_work(capsys):
    assert main(["paper", "--out", "/proc/planarik-figs/deeper"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "--out /proc/planarik-figs/deeper: cannot write in folder /proc" in captured.err


@pytest.mark.parametrize("where", [".", "", "long", "new/deeper"])
def test_check_folder_takes_any_folder_name(tmp_path, monkeypatch, where):
    # "." and "" have no name to build a probe from; a 250-character name has no room for one.
    monkeypatch.chdir(tmp_path)
    where = "f" * 250 if where == "long" else where
    assert check_folder(where) == Path(where)
    assert _names(tmp_path) == []  # the probe is gone, and nothing was made


def test_a_long_file_name_is_checked_and_written(tmp_path):
    # A probe or temporary file named after a 250-character output name was too long a name
    # itself: the check refused it, or the write failed after all the work.
    out = tmp_path / ("f" * 246 + ".npz")
    assert check_writable(out) == out
    assert _names(tmp_path) == []
    with open_atomically(out) as handle:
        np.savez(handle, x=np.arange(3))
    assert _names(tmp_path) == [out.name]
    np.testing.assert_array_equal(np.load(out)["x"], np.arange(3))


def test_check_writable_leaves_nothing_behind(tmp_path):
    assert check_writable(tmp_path / "o.npz") == tmp_path / "o.npz"
    assert _names(tmp_path) == []
    (tmp_path / "o.npz").write_bytes(b"kept")
    check_writable(tmp_path / "o.npz")
    assert _names(tmp_path) == ["o.npz"] and (tmp_path / "o.npz").read_bytes() == b"kept"


def test_open_atomically_writes_the_named_file_and_cleans_up_on_failure(tmp_path):
    out = tmp_path / "X.NPZ"
    with open_atomically(out) as handle:
        np.savez(handle, a=np.arange(3))
    assert _names(tmp_path) == ["X.NPZ"]
    with np.load(out) as z:
        np.testing.assert_array_equal(z["a"], [0, 1, 2])
    for error in (RuntimeError, KeyboardInterrupt):
        with pytest.raises(error), open_atomically(out) as handle:
            handle.write(b"partial")
            raise error
        assert _names(tmp_path) == ["X.NPZ"]
        with np.load(out) as z:  # the previous file, untouched
            np.testing.assert_array_equal(z["a"], [0, 1, 2])


def test_write_atomically_refuses_a_writer_that_wrote_elsewhere(tmp_path):
    # np.savez on a name that ends in upper-case .NPZ appends .npz: the temporary name now ends
    # in the lower-case suffix, and an empty temporary file is an error, never an empty output.
    out = tmp_path / "X.NPZ"
    write_atomically(out, lambda tmp: np.savez(tmp, a=np.arange(3)))
    with np.load(out) as z:
        np.testing.assert_array_equal(z["a"], [0, 1, 2])
    with pytest.raises(OSError, match="produced no data"):
        write_atomically(tmp_path / "Y.NPZ", lambda tmp: None)
    assert _names(tmp_path) == ["X.NPZ"]


# --- 2. CSV input: every row solved or an error ---------------------------------------------------


@pytest.mark.parametrize(
    ("text", "line", "shown"),
    [
        ("1,2x\n3,8.744\n1,1\n", 1, "'1,2x'"),
        ("0x10,2\n3,8.744\n1,1\n", 1, "'0x10,2'"),
        ("3,8.744\n1,2x\n1,1\n", 2, "'1,2x'"),
        ("x,y\n3,8.744\n1_0,1\n", 3, "'1_0,1'"),
        ("x,y\n3,8.744\nu,v\n", 3, "'u,v'"),
        ("3,8.744\n1,1,1\n", 2, "'1,1,1'"),
        ("3,8.744\n1,\n", 2, "'1,'"),
        ("3,8.744\n1;1\n", 2, "'1;1'"),
        ("3,8.744\n\n# a comment\n1 1\n", 4, "'1 1'"),
        ("x,2\n3,8.744\n", 1, "'x,2'"),
        ("@@@\n", 1, "'@@@'"),
        ('"1","2"\n', 1, '\'"1","2"\''),
    ],
)
def test_a_bad_csv_row_is_an_error_naming_the_file_line_and_text(inputs, capsys, text, line, shown):
    (inputs / "t.csv").write_text(text)
    assert _batch(inputs, inputs / "o.npz", targets="t.csv") == 2
    err = _error_line(capsys, "batch")
    assert f"targets file {inputs / 't.csv'}" in err
    assert f"line {line} " in err and shown in err, err
    assert not (inputs / "o.npz").exists()


@pytest.mark.parametrize(
    ("text", "line"),
    [("3,8.744\n1,nan\n", 2), ("x,y\n3,8.744\n1e400,1\n", 3), ("-inf,1\n", 1)],
)
def test_a_csv_row_that_is_not_finite_names_its_line(inputs, capsys, text, line):
    (inputs / "t.csv").write_text(text)
    assert _batch(inputs, inputs / "o.npz", targets="t.csv") == 2
    assert f"line {line} is not finite" in _error_line(capsys, "batch")


def test_a_one_line_garbage_csv_is_not_reported_empty(inputs, capsys):
    (inputs / "t.csv").write_text("1,2x\n")
    assert _batch(inputs, inputs / "o.npz", targets="t.csv") == 2
    err = _error_line(capsys, "batch")
    assert "empty" not in err and "line 1" in err and "'1,2x'" in err
    (inputs / "t.csv").write_text("x,y\n")
    assert _batch(inputs, inputs / "o.npz", targets="t.csv") == 2
    err = _error_line(capsys, "batch")
    assert "empty" not in err and "header (line 1: 'x,y') but no rows of numbers" in err
    for empty in ("", "\n\n", "# only a comment\n"):
        (inputs / "t.csv").write_text(empty)
        assert _batch(inputs, inputs / "o.npz", targets="t.csv") == 2
        assert "is empty" in _error_line(capsys, "batch")


@pytest.mark.parametrize(
    "text",
    [
        "3,8.744\n1,1\n20,0\n-2,5\n",
        "x,y\n3,8.744\n1,1\n20,0\n-2,5\n",
        '"x [m]", "y [m]"\n3,8.744\n1,1\n20,0\n-2,5\n',
        "\ufeffx,y\r\n3,8.744\r\n1,1\r\n20,0\r\n-2,5\r\n",
        "# targets\n\nx,y\n 3 , 8.744 \n1,1 # one\n\n   \n20,0\n-2,5",
        "3.0e0,8744e-3\n+1,1.\n20,.0\n-2,5\n",
    ],
)
def test_every_csv_row_given_is_a_row_solved(inputs, capsys, text):
    (inputs / "t.csv").write_bytes(text.encode("utf-8"))
    assert _batch(inputs, inputs / "o.npz", targets="t.csv") == 0
    assert "of 4 targets" in capsys.readouterr().out
    with np.load(inputs / "o.npz") as z:
        np.testing.assert_array_equal(z["link_angles"], _expected().link_angles)


def test_the_header_of_a_seeds_csv_and_a_shared_seed(inputs, capsys):
    (inputs / "s.csv").write_text("q1,q2,q3,q4,q5\n" + ",".join(repr(float(v)) for v in Q0) + "\n")
    assert _batch(inputs, inputs / "o.npz", seeds="s.csv") == 0
    with np.load(inputs / "o.npz") as z:
        np.testing.assert_array_equal(z["link_angles"], _expected().link_angles)


def test_a_csv_that_is_not_utf8_is_an_error(inputs, capsys):
    (inputs / "t.csv").write_bytes(b"3,8.744\n1,\xff\n")
    assert _batch(inputs, inputs / "o.npz", targets="t.csv") == 2
    assert "not UTF-8" in _error_line(capsys, "batch")


def test_plan_waypoints_csv_names_the_bad_line(tmp_path, capsys):
    (tmp_path / "w.csv").write_text("x,y\n0,10\n1,1O\n")
    argv = ["plan", "--lengths", LENGTHS, "--q0-deg", "150,90,80,60,40"]
    assert main([*argv, "--waypoints", str(tmp_path / "w.csv")]) == 2
    assert "line 3 is not a row of numbers: '1,1O'" in _error_line(capsys, "plan")


_FIELDS = ["1", "-2.5", "3e2", ".5", "7.", "nan", "inf", "x", "y", "1x", "0x10", "1_0", "", " 4 "]
_LINES = st.one_of(
    st.lists(st.sampled_from(_FIELDS), min_size=1, max_size=3).map(",".join),
    st.sampled_from(["", "   ", "# c", "x,y", "1,2 # c"]),
)


def _reference_rows(lines):
    """What the loader must return: one row per line that is not blank or a comment, after an
    optional first non-numeric line; None where it must raise."""
    content = [t for t in (line.split("#", 1)[0].strip() for line in lines) if t]
    if not content:
        return None
    first = [f.strip() for f in content[0].split(",")]
    if all(f in ("x", "y") for f in first):  # of _FIELDS, only these name a column
        content = content[1:]
    rows = []
    for text in content:
        try:
            rows.append([float(f) for f in text.split(",") if "_" not in f])
        except ValueError:
            return None
        if len(rows[-1]) != len(text.split(",")) or len(rows[-1]) != len(rows[0]):
            return None
    if not rows or not np.isfinite(rows).all():
        return None
    return np.array(rows)


@given(st.lists(_LINES, max_size=6), st.sampled_from(["\n", "\r\n"]))
def test_the_csv_loader_returns_every_row_or_raises(tmp_path_factory, lines, newline):
    path = tmp_path_factory.mktemp("csv") / "t.csv"
    path.write_bytes(newline.join(lines).encode("utf-8"))
    expected = _reference_rows(lines)
    if expected is None:
        with pytest.raises(InputFileError):
            load_array(path, "targets")
    else:
        np.testing.assert_array_equal(load_array(path, "targets"), expected)


# --- .npy / .npz: unchanged behaviour, pinned -----------------------------------------------------


def test_npy_and_npz_inputs_of_any_real_dtype_and_suffix_case(inputs, capsys):
    with open(inputs / "T.NPY", "wb") as handle:  # np.save would append .npy to the name
        np.save(handle, TARGETS.astype(np.float32))
    np.savez(inputs / "i.npz", seeds=Q0[None], targets=TARGETS)
    expected32 = planarik.solve_batch([4, 3.5, 3, 2.5, 2], Q0, TARGETS.astype(np.float32))
    assert _batch(inputs, inputs / "o.npz", targets="T.NPY") == 0
    with np.load(inputs / "o.npz") as z:
        np.testing.assert_array_equal(z["link_angles"], expected32.link_angles)
    assert _batch(inputs, inputs / "o.npz", targets="i.npz", seeds="i.npz") == 0
    with np.load(inputs / "o.npz") as z:
        np.testing.assert_array_equal(z["link_angles"], _expected().link_angles)
    np.save(inputs / "int.npy", np.array([[3, 8], [1, 1]], dtype=np.int16))
    assert _batch(inputs, inputs / "o.npz", targets="int.npy") == 0


@pytest.mark.parametrize(
    ("array", "message"),
    [
        (np.zeros((0, 2)), "holds no targets"),
        (np.zeros(2), "expected shape (B, 2)"),
        (np.ones((3, 2), dtype=bool), "expected numbers, got dtype bool"),
        (np.ones((3, 2), dtype=complex), "expected numbers, got dtype complex128"),
        (np.array([[1.0, 2.0], [3.0, np.inf]]), "row 1 (counting from 0) is not finite"),
        (np.array([["1", "2"]]), "expected numbers"),
    ],
)
def test_bad_npy_targets_exit_2(inputs, capsys, array, message):
    np.save(inputs / "bad.npy", array)
    assert _batch(inputs, inputs / "o.npz", targets="bad.npy") == 2
    assert message in _error_line(capsys, "batch")


def test_npy_and_npz_of_pickled_objects_are_refused(inputs, capsys):
    np.save(inputs / "obj.npy", np.array([[1.0, None]], dtype=object), allow_pickle=True)
    np.savez(inputs / "obj.npz", targets=np.array([[1.0, None]], dtype=object))
    np.savez(inputs / "none.npz")
    for name, message in [
        ("obj.npy", "could not be read"),
        ("obj.npz", "could not be read"),
        ("none.npz", "holds no arrays"),
    ]:
        assert _batch(inputs, inputs / "o.npz", targets=name) == 2
        assert message in _error_line(capsys, "batch")


def test_damaged_npy_and_npz_files_are_errors_never_tracebacks(tmp_path):
    # Truncations and byte flips once raised zlib.error, tokenize.TokenError (a .npy header)
    # and NotImplementedError (zip compression method) past the loader's error handling.
    arrays = {"targets": np.random.default_rng(0).uniform(-5, 5, (40, 2))}
    blobs = {}
    for name, save in [("y.npy", np.save), ("u.npz", np.savez), ("z.npz", np.savez_compressed)]:
        buf = io.BytesIO()
        save(buf, arrays["targets"]) if name.endswith(".npy") else save(buf, **arrays)
        blobs[name] = buf.getvalue()
    rng = random.Random(4)
    for name, blob in blobs.items():
        for trial in range(300):
            data = bytearray(blob)
            if trial % 2:
                data = data[: rng.randrange(len(data))]
            else:
                for _ in range(rng.randrange(1, 4)):
                    data[rng.randrange(len(data))] = rng.randrange(256)
            path = tmp_path / name
            path.write_bytes(bytes(data))
            try:
                np.asarray(load_array(path, "targets", key="targets")).sum()
            except InputFileError as exc:
                assert "\n" not in str(exc)


def test_an_npz_named_npy_and_an_npy_named_npz_are_errors(inputs, capsys):
    np.savez(inputs / "zip.npz", targets=TARGETS)
    os.replace(inputs / "zip.npz", inputs / "zip.npy")
    np.save(inputs / "plain.npy", TARGETS)
    os.replace(inputs / "plain.npy", inputs / "plain.npz")
    assert _batch(inputs, inputs / "o.npz", targets="zip.npy") == 2
    assert "is not an .npy file" in _error_line(capsys, "batch")
    assert _batch(inputs, inputs / "o.npz", targets="plain.npz") == 2
    assert "is not an .npz archive" in _error_line(capsys, "batch")
