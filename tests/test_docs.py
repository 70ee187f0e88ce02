"""Every ```python block of README.md and docs/*.md runs as pasted.

The rule the pages are written to: **the blocks of one page run in order, in one namespace**, so
a block may use what an earlier block of the same page defined, never what another page did.
Each page runs in its own fresh temporary working directory, so the files its blocks write never
land in the repository; that directory holds a copy of ``docs/examples/``, so a block reads a
committed file by the path a reader at the checkout's root would use
(``docs/examples/robot.urdf``).

Each block is one test, its id the page and the line of its opening fence (``README.md:57``).
Its code is compiled under the page's name with its lines in place, so a traceback names the
page and the line in it. Blocks run in the page's order; a block selected on its own (``-k``)
first runs the page's earlier blocks.

A block that needs an optional extra (dask, zarr, matplotlib, yourdfpy, toppra, shapely) is
skipped, with the module and the block named, only when that module is not installed. matplotlib
draws with the Agg backend, into the page's directory. A subprocess a block starts imports the same
planarik as the test.
"""

from __future__ import annotations

import os
import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import pytest

import planarik

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

# A fence of three or more backticks, optionally indented (in a list), opening a python block.
OPENING = re.compile(r"^(?P<indent>[ ]*)(?P<fence>`{3,})python[ \t]*$")

# What a block needs beyond numpy and planarik, read off its text: the optional modules it names,
# and planarik's entry points that import one of them.
NEEDS = (
    (re.compile(r"\bdask\b"), "dask"),
    (re.compile(r"\bdistributed\b"), "distributed"),
    (re.compile(r"\bzarr\b"), "zarr"),
    (re.compile(r"\bmatplotlib\b|\bplanarik\.plot\b|\bfrom planarik import plot\b"), "matplotlib"),
    (re.compile(r"\bfrom_urdf\b"), "yourdfpy"),
    (re.compile(r"\bretime\b"), "toppra"),
    (re.compile(r"\bshapely\b|\bscene_io\b|\bfrom_shapely\b|\bfrom_geojson\b"), "shapely"),
)


@dataclass(frozen=True)
class Block:
    page: str  # relative to the repository root
    line: int  # 1-based line of the opening fence
    index: int  # position among the page's python blocks
    code: str

    @property
    def id(self) -> str:
        return f"{self.page}:{self.line}"

    def needs(self) -> list[str]:
        return [module for pattern, module in NEEDS if pattern.search(self.code)]


def python_blocks(name: str, text: str) -> list[Block]:
    """The ```python blocks of the page ``name`` whose text is given, in order, unindented."""
    lines = text.splitlines()
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        opening = OPENING.match(lines[i])
        i += 1
        if opening is None:
            continue
        indent, fence, start = len(opening["indent"]), opening["fence"], i
        while i < len(lines) and lines[i].strip() != fence:
            i += 1
        if i == len(lines):
            raise AssertionError(f"{name}:{start}: the ```python block is never closed")
        body = [line[indent:] if line[:indent].isspace() else line for line in lines[start:i]]
        # Blank lines in front, so that line k of the code is line k of the page.
        code = "\n" * start + "\n".join(body) + "\n"
        blocks.append(Block(name, start, len(blocks), code))
        i += 1
    return blocks


BLOCKS = [
    block
    for page in PAGES
    for block in python_blocks(page.relative_to(ROOT).as_posix(), page.read_text(encoding="utf-8"))
]


@dataclass
class PageRun:
    """One page's namespace and working directory, and how many of its blocks have run."""

    workdir: Path
    namespace: dict = field(default_factory=lambda: {"__name__": "__main__"})
    done: int = 0


RUNS: dict[str, PageRun] = {}


def new_run(page: str, tmp_path_factory: pytest.TempPathFactory) -> PageRun:
    workdir = tmp_path_factory.mktemp(Path(page).stem)
    shutil.copytree(ROOT / "docs" / "examples", workdir / "docs" / "examples")
    return PageRun(workdir)


def run_block(block: Block, run: PageRun, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run the block in the page's namespace, from the page's directory."""
    run.done = block.index + 1  # a failing block still lets the page's later blocks be tried
    for module in block.needs():
        pytest.importorskip(module, reason=f"{block.id} needs {module}")
    monkeypatch.chdir(run.workdir)
    # A subprocess a block starts (python -m planarik) imports the planarik this test imports,
    # even where PYTHONPATH is relative to the checkout.
    package_root = str(Path(planarik.__file__).resolve().parents[1])
    inherited = [entry for entry in os.environ.get("PYTHONPATH", "").split(os.pathsep) if entry]
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([package_root, *inherited]))
    if "matplotlib" in block.needs():
        import matplotlib

        matplotlib.use("Agg")
    try:
        exec(compile(block.code, block.page, "exec"), run.namespace)
    except Exception as exc:
        raise AssertionError(f"{block.page}:{failing_line(exc, block.page)}: {exc!r}") from exc
    finally:
        if "matplotlib" in block.needs():
            import matplotlib.pyplot as plt

            plt.close("all")


def failing_line(exc: BaseException, page: str) -> int | None:
    """The line of the page where the exception was raised: its innermost frame in the page."""
    line, tb = None, exc.__traceback__
    while tb is not None:
        if tb.tb_frame.f_code.co_filename == page:
            line = tb.tb_lineno
        tb = tb.tb_next
    return line


def test_the_pages_have_python_blocks():
    # A change to the fence pattern that found nothing would otherwise pass vacuously.
    per_page = {page: sum(b.page == page for b in BLOCKS) for page in {b.page for b in BLOCKS}}
    assert per_page.get("README.md", 0) >= 1, per_page
    assert per_page.get("docs/usage.md", 0) >= 10, per_page
    assert len(per_page) >= 7, per_page
    assert len(BLOCKS) >= 23, per_page


def test_a_broken_block_fails_naming_its_page_and_line(tmp_path, monkeypatch):
    page = "\n".join(
        [
            "# A page",  # line 1
            "",
            "- a list item with a block in it:",
            "",
            "  ```python",  # line 5: the first block, indented in the list
            "  answer = 6 * 7",
            "  ```",
            "",
            "```python",  # line 9: the second block, using the first one's name
            "assert answer == 42",
            "print(undefined_name)",  # line 11
            "```",
        ]
    )
    first, second = python_blocks("broken.md", page)
    assert (first.id, second.id) == ("broken.md:5", "broken.md:9")
    run = PageRun(tmp_path)
    run_block(first, run, monkeypatch)
    with pytest.raises(AssertionError, match=r"^broken\.md:11: NameError"):
        run_block(second, run, monkeypatch)


@pytest.mark.parametrize("block", BLOCKS, ids=[block.id for block in BLOCKS])
def test_block_runs_as_pasted(block, tmp_path_factory, monkeypatch):
    run = RUNS.get(block.page)
    if run is None or run.done > block.index:  # the page's first block, or the page rerun
        run = RUNS[block.page] = new_run(block.page, tmp_path_factory)
    earlier = [b for b in BLOCKS if b.page == block.page and run.done <= b.index < block.index]
    for previous in earlier:  # only when this block was selected without them
        try:
            run_block(previous, run, monkeypatch)
        except pytest.skip.Exception:
            pass  # a block that needs an extra defines nothing the page's other blocks use
        except Exception as exc:
            raise AssertionError(
                f"{block.id} needs the earlier {previous.id}, which failed"
            ) from exc
    run_block(block, run, monkeypatch)
