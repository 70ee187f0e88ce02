"""`planarik paper`: the six tables beside the published values, within the bounds derived in
docs/paper.md, and the figures (or a clear note when matplotlib is missing)."""

from __future__ import annotations

import builtins
import json
from pathlib import Path

import numpy as np
import pytest

from planarik import cli, paper

FIGURES = (
    "fig11-12_initial_pose_and_path.png",
    "fig14_plan_initial_seeding.png",
    "fig15_plan_previous_seeding.png",
    "fig16_manipulability.png",
)


def test_prints_six_tables_within_the_design_bounds_and_writes_the_figures(tmp_path, capsys):
    assert cli.main(["paper", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for number in range(1, 7):
        assert f"Table {number}:" in out
    assert out.count("-> within bound (docs/paper.md)") == 6
    assert "OUTSIDE" not in out
    assert "their own link-length error" in out
    from PIL import Image

    for name in FIGURES:
        with Image.open(tmp_path / name) as image:
            pixels = np.asarray(image.convert("L"), dtype=float)
        assert image.size[0] >= 400 and image.size[1] >= 300
        assert pixels.std() > 5  # not blank


def test_without_matplotlib_it_still_prints_the_tables_and_says_how_to_get_figures(
    tmp_path, capsys, monkeypatch
):
    real_import = builtins.__import__

    def no_matplotlib(name, *args, **kwargs):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError("No module named 'matplotlib'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    assert cli.main(["paper", "--out", str(tmp_path / "figs")]) == 0
    captured = capsys.readouterr()
    assert captured.out.count("-> within bound (docs/paper.md)") == 6
    assert 'pip install "planarik[plot]"' in captured.err
    assert not (tmp_path / "figs").exists()


def test_every_table_agrees_within_its_bound():
    tables = paper.table_comparisons(paper.plans(paper.example()))
    assert [t.number for t in tables] == [1, 2, 3, 4, 5, 6]
    for table in tables:
        assert table.within, (table.number, table.worst)


def test_the_packaged_tables_are_the_published_ones():
    here = Path(__file__).parent / "data" / "paper_tables.json"
    assert paper.published() == json.loads(here.read_text())


@pytest.mark.parametrize("argv", [["paper", "--bogus"], ["nonsense"]])
def test_bad_arguments_exit_with_status_2(argv, capsys):
    with pytest.raises(SystemExit) as exit_info:
        cli.main(argv)
    assert exit_info.value.code == 2
