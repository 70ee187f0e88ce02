"""Fuzz the inputs planarik must refuse when they cannot be right: URDF text and plans to time.

Two input classes, one property: the call raises a :class:`planarik.PlanarikError` (where the
input is bad) or returns a correct result; never another exception, never a warning (run under
``warnings.simplefilter("error")``), never a byte on stdout or stderr (file descriptors 1 and 2
are redirected around the call, so output from C, libxml2's included, is caught too) and never a
log record that Python's last-resort handler would print.

1. **URDF text** for :func:`planarik.urdf.read_urdf`: a random planar arm written by
   :meth:`PlanarArm.to_urdf`, then mutated (see ``URDF_MUTATIONS``): cut short, garbage after
   the root, deep nesting, mismatched tags, entities (billion laughs, external and parameter
   entities reading a secret file), other DOCTYPEs, duplicate names, missing attributes,
   dangling links, bad numbers, many roots, a wrong root, bad encodings, a string that is not
   XML; or given legal noise (comments, processing instructions, whitespace, BOMs, UTF-16, other
   spellings of the same numbers) that must read as the same arm. A refusal's message is one
   line under 1000 characters and never holds the secret file's content.
2. **Degenerate plans** for :func:`planarik.retime`: exact and near repeats, extreme limits,
   angles near +-pi and huge multiples of 2 pi, status mixes under ``allow_status``, one and two
   rows, ``dt`` from the smallest double to longer than the motion. An accepted call must give
   a finite duration, sample times strictly increasing from 0, every sample and the law itself
   within the limits (exactly: the module stretches time by 1e-12 past the exact maxima so that
   rounding cannot cross them), at rest at both ends, no faster than the textbook rest-to-rest
   motion of each joint allows, and the plan's poses in order (modulo 2 pi, to the merge
   tolerance of 64 ulps that ``retime`` documents).

Run it with atheris (``pip install ".[fuzz]"``)::

    python fuzz/python_inputs.py -max_total_time=600         # ten minutes; libFuzzer flags
    python fuzz/python_inputs.py fuzz/artifacts/crash-...    # replay one reproducer

A finding is saved as ``fuzz/artifacts/crash-<sha1>`` and the run exits non-zero.
``tests/test_fuzz_inputs.py`` runs the same generator and property under Hypothesis.
"""

from __future__ import annotations

import atexit
import collections
import contextlib
import io
import logging
import math
import os
import re
import shutil
import sys
import tempfile
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
if __name__ == "__main__":  # coverage of planarik's Python code guides atheris
    import atheris

    with atheris.instrument_imports(include=["planarik"]):
        import planarik
        import planarik.timing
        import planarik.urdf.read
else:
    import planarik
    import planarik.timing
    import planarik.urdf.read
import python_api  # noqa: E402 - the same choices and runner as the API fuzzer
from python_api import AtherisSource, Source  # noqa: E402

from planarik.results import Plan  # noqa: E402

CORPUS = Path(__file__).resolve().parent / "corpus" / "python_inputs"
SCRATCH = Path(tempfile.mkdtemp(prefix="planarik-fuzz-inputs-"))
atexit.register(shutil.rmtree, SCRATCH, True)
SECRET = "planarik-secret-d41d8cd98f00b204"
"""The content of a file the external entities point at: it must never come back."""
(SCRATCH / "secret.txt").write_text(SECRET)
EPS = float(np.finfo(np.float64).eps)


class Finding(AssertionError):
    """planarik did something other than refuse with a PlanarikError or return a right result."""


@dataclass
class Case:
    """One call, and what its outcome must be."""

    describe: str
    call: Callable[[], Any]
    check: Callable[[Any], None]  # raises AssertionError for a wrong result
    refused: Callable[[planarik.PlanarikError], None]  # raises AssertionError for a bad refusal
    follow: Callable[[Any], Case | None] | None = None  # a second call made of the first's result


# --- the guard: no exception but PlanarikError, no warning, no output -----------------------------


class _Records(logging.Handler):
    def __init__(self) -> None:
        super().__init__(logging.WARNING)  # what logging's last resort would print
        self.records: list[logging.LogRecord] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append(record)


@contextlib.contextmanager
def _silent(output: list[str]):
    """Redirects fds 1 and 2 (and sys.stdout/err, and the root logger) for the call; appends
    whatever came out to ``output``."""
    for stream in (sys.stdout, sys.stderr):
        stream.flush()
    saved = [os.dup(1), os.dup(2)]
    records = _Records()
    root = logging.getLogger()
    with tempfile.TemporaryFile() as sink:
        text = io.StringIO()
        os.dup2(sink.fileno(), 1)
        os.dup2(sink.fileno(), 2)
        root.addHandler(records)
        try:
            with contextlib.redirect_stdout(text), contextlib.redirect_stderr(text):
                yield
        finally:
            root.removeHandler(records)
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            sink.seek(0)
            raw = sink.read().decode("utf-8", "replace")
            logged = "".join(f"log {r.levelname}: {r.getMessage()}\n" for r in records.records)
            output.append(raw + text.getvalue() + logged)


def run_case(case: Case) -> None:
    """Call, and raise Finding unless the outcome is a fair refusal or a correct result."""
    output: list[str] = []
    error: planarik.PlanarikError | None = None
    result = None
    try:
        with _silent(output), warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                result = case.call()
            except planarik.PlanarikError as exc:
                error = exc
    except Exception as exc:  # another exception, or a warning made one
        raise Finding(f"{type(exc).__name__}: {str(exc)[:500]}\n  {case.describe}") from exc
    if output[0]:
        raise Finding(f"output during the call: {output[0][:500]!r}\n  {case.describe}")
    try:
        with np.errstate(all="ignore"):  # the checks' own arithmetic on extreme values
            if error is not None:
                message = str(error)
                assert message and "\n" not in message, f"message not one line: {message!r}"
                assert len(message) < 1000, f"message of {len(message)} characters"
                assert SECRET not in message, "the secret file's content is in the message"
                case.refused(error)
            else:
                case.check(result)
    except AssertionError as exc:
        what = f"{type(error).__name__}: {error}"[:500] if error is not None else "a result"
        raise Finding(f"{exc}\n  outcome: {what}\n  {case.describe}") from None
    if error is None and case.follow is not None:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            then = case.follow(result)
        if then is not None:
            run_case(then)


# --- URDF: a valid arm's file, mutated -----------------------------------------------------------


def _angle(src: Source) -> float:
    return (src.int(-(10**6), 10**6) / 10**6) * math.pi


def random_arm(src: Source) -> planarik.PlanarArm:
    """2-5 links within a factor 100 of each other (so that reading one back is exact to
    1e-12 of its reach), at any scale from 1e-3 to 1e3, with limits, offsets, signs and a base."""
    n = src.int(2, 5)
    scale = 10 ** (src.int(-3000, 3000) / 1000)
    lengths = [scale * 10 ** (src.int(-1000, 1000) / 1000) for _ in range(n)]
    limits = None
    if src.chance(60):
        rows = []
        for _ in range(n):
            if src.chance(30):
                rows.append((-math.inf, math.inf))  # a continuous joint
            else:
                lower = min(_angle(src), math.pi - 1e-3)
                rows.append((lower, lower + 1e-3 + src.int(0, 10**6) / 10**6 * 6.0))
        limits = np.array(rows)
    return planarik.PlanarArm(
        lengths,
        limits,
        joint_offsets=[_angle(src) for _ in range(n)],
        joint_signs=[src.pick((1.0, -1.0)) for _ in range(n)],
        height=scale * src.int(-1000, 1000) / 1000,
        base_offset=[scale * src.int(-1000, 1000) / 1000 for _ in range(2)],
    )


def _positions(text: str, needle: str) -> list[int]:
    out, at = [], text.find(needle)
    while at >= 0:
        out.append(at)
        at = text.find(needle, at + 1)
    return out


def _between_elements(src: Source, text: str, insert: str) -> str:
    """``insert`` after a random ``>`` that ends a line (between elements, after the prolog)."""
    at = src.pick(_positions(text, ">\n")) + 1
    return text[:at] + insert + text[at:]


def _respell(src: Source, text: str) -> str:
    """Another spelling of the same numbers in one xyz/rpy/lower/upper attribute."""
    spots = list(re.finditer(r'(xyz|rpy|lower|upper)="([^"]*)"', text))
    spot = src.pick(spots)

    def spell(word: str) -> str:
        kind = src.int(0, 4)
        if kind == 0 and not word.startswith(("-", "+")):  # respelled twice: one sign only
            return "+" + word
        if kind == 1 and "e" not in word:
            return word + "e0"
        if kind == 2:
            return word.upper()  # 1e-05 as 1E-05
        if kind == 3 and "." in word and "e" not in word:
            return word + "000"
        return word

    words = src.pick((" ", "  ", "\t", "\n ")).join(spell(w) for w in spot.group(2).split())
    value = src.pick(("", " ")) + words + src.pick(("", " ", "\n"))
    return text[: spot.start(2)] + value + text[spot.end(2) :]


def noise(src: Source, text: str) -> str | bytes:
    """Legal changes that leave the arm as it is."""
    for _ in range(src.int(1, 4)):
        kind = src.int(0, 5)
        if kind == 0:
            text = _between_elements(src, text, "<!-- a comment - with <tags> & 'quotes' -->")
        elif kind == 1:
            text = _between_elements(src, text, src.pick(("<?planarik note?>", "<?pi a='1'?>")))
        elif kind == 2:
            text = _between_elements(src, text, src.pick(("\n\n", "\t  \r\n", "   ")))
        elif kind == 3:
            text = _respell(src, text)
        elif kind == 4:
            text = text + src.pick(("\n<!-- after -->\n", "\n\n  ", "<?after?>"))
        else:
            declarations = ('<?xml version="1.0" encoding="UTF-8"?>', "", "<?xml version='1.0'?>")
            text = text.replace('<?xml version="1.0"?>', src.pick(declarations), 1)
    encoding = src.int(0, 5)
    if encoding == 0:
        return b"\xef\xbb\xbf" + text.encode("utf-8")  # a UTF-8 byte order mark
    if encoding == 1 and text.startswith("<?xml"):
        declared = '<?xml version="1.0" encoding="UTF-16"?>' + text[text.index("?>") + 2 :]
        return declared.encode("utf-16")
    if encoding == 2:
        return text.encode("utf-16")  # with its byte order mark
    return text


def _laughs(src: Source, text: str) -> str:
    levels = src.int(2, 10)
    entities = ['<!ENTITY e0 "ha">'] + [
        f'<!ENTITY e{k} "{f"&e{k - 1};" * 10}">' for k in range(1, levels)
    ]
    use = f"&e{levels - 1};"
    doc = _doctype(text, "".join(entities))
    if src.chance(50):
        return doc.replace('name="planarik_arm"', f'name="{use}"', 1)
    return doc.replace('<link name="base_link" />', f'<link name="base_link">{use}</link>', 1)


def _doctype(text: str, internal: str | None) -> str:
    doctype = "<!DOCTYPE robot>" if internal is None else f"<!DOCTYPE robot [{internal}]>"
    return text.replace("<robot ", doctype + "\n<robot ", 1)


def _external(src: Source, text: str) -> str:
    uri = (SCRATCH / "secret.txt").as_uri()
    kind = src.int(0, 3)
    if kind == 0:  # in an attribute
        doc = _doctype(text, f'<!ENTITY x SYSTEM "{uri}">')
        return doc.replace('name="planarik_arm"', 'name="&x;"', 1)
    if kind == 1:  # in text
        doc = _doctype(text, f'<!ENTITY x SYSTEM "{uri}">')
        return doc.replace('<link name="base_link" />', '<link name="base_link">&x;</link>', 1)
    if kind == 2:  # a parameter entity
        return _doctype(text, f'<!ENTITY % p SYSTEM "{uri}"> %p;')
    return text.replace("<robot ", f'<!DOCTYPE robot SYSTEM "{uri}">\n<robot ', 1)


def _other_doctype(src: Source, text: str) -> str:
    if src.chance(50):
        return _doctype(text, None)
    defaults = _doctype(text, '<!ATTLIST link name CDATA "zz">')
    return defaults.replace('<link name="link1">', "<link>", 1)


def _duplicate(src: Source, text: str) -> str:
    if src.chance(50):
        return text.replace('<link name="tool" />', '<link name="tool" />\n<link name="tool" />')
    return text.replace('name="tool_joint"', 'name="joint1"', 1)


def _missing(src: Source, text: str, n: int) -> str:
    k = src.int(1, n)
    kind = src.int(0, 4)
    if kind == 0:
        return text.replace(f'<link name="link{k}">', "<link>", 1)
    if kind == 1:
        return text.replace(f'<joint name="joint{k}"', "<joint", 1)
    if kind == 2:
        return text.replace(f'name="joint{k}" type="', f'name="joint{k}" kind="', 1)
    end = src.pick(("parent", "child"))
    link = f"link{k - 1}" if end == "parent" and k > 1 else f"link{k}"
    if end == "parent" and k == 1:
        link = "base_link"
    old = f'<{end} link="{link}" />'
    return text.replace(old, f"<{end} />" if kind == 3 else "", 1)


def _dangling(src: Source, text: str, n: int) -> str:
    k = src.int(1, n)
    end = src.pick(("parent", "child"))
    return text.replace(f'<{end} link="link{k}" />', f'<{end} link="nowhere" />', 1)


BAD_NUMBERS = ("nan", "NaN", "inf", "-Infinity", "1e400", "-1e400", "1_0", "0x1", "", "1,0")
BAD_NUMBERS += ("\u0661", "1 0", "1 0 0 0", "0 0 0 0 0", "1e", ".", "--1", "1.0.0", "\u00a01")


def _bad_number(src: Source, text: str, visual: bool) -> str:
    """A bad number in a joint's origin or axis, or (``visual``) in a link's visual origin."""
    pattern = r"<visual>.*?</visual>" if visual else r"<joint .*?</joint>"
    joint = src.pick(list(re.finditer(pattern, text, re.S)))
    body = joint.group(0)
    spots = list(re.finditer(r'<(origin|axis) [^>]*?\b(xyz|rpy)="([^"]*)"', body))
    spot = src.pick(spots)
    words = spot.group(3).split()
    bad = src.pick(BAD_NUMBERS)
    if src.chance(50) and len(words) == 3:
        words[src.int(0, 2)] = bad
        value = " ".join(words)
    else:
        value = bad
    body = body[: spot.start(3)] + value + body[spot.end(3) :]
    return text[: joint.start()] + body + text[joint.end() :]


def _wrong_root(src: Source, text: str) -> str:
    kind = src.int(0, 3)
    if kind == 0:
        return text.replace("<robot ", "<robo ", 1).replace("</robot>", "</robo>")
    if kind == 1:
        return text.replace("<robot ", '<robot xmlns="urn:planarik" ', 1)
    if kind == 2:
        text = text.replace("<robot ", '<u:robot xmlns:u="urn:planarik" ', 1)
        return text.replace("</robot>", "</u:robot>")
    return text.replace(' name="planarik_arm"', "", 1)


def _bad_bytes(src: Source, text: str) -> bytes:
    data = text.encode("utf-8")
    at = src.int(data.index(b"<robot"), len(data) - 1)
    bad = src.pick((b"\x00", b"\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\x80", b"\xf8\x88\x80\x80"))
    return data[:at] + bad + data[at:]


def _not_xml(src: Source, text: str) -> str:
    """A string that does not start with ``<`` (after a byte order mark and white space, which
    XML text may begin with) is a file name: it must be refused as one."""
    lead = src.pick(("x", "\u200b", "robot.urdf ", "a/" * 2100, "n" * 300, "\ufeffx"))
    return lead + (text if src.chance(50) else "")


def _nesting(src: Source, text: str) -> str:
    depth = src.pick((254, 255, 256, 257, 10**5))
    return text.replace("\n  <link", "\n" + "<x>" * depth + "</x>" * depth + "\n  <link", 1)


def _loose_links(count: int, text: str) -> str:
    loose = "".join(f'<link name="u{k}"/>' for k in range(count))
    return text.replace("</robot>", loose + "</robot>")


def _urdf_case(src: Source) -> Case:
    arm = random_arm(src)
    path = SCRATCH / "arm.urdf"
    text = arm.to_urdf(path).read_text()
    n = arm.n
    expect = "refuse"  # or "same" (the arm written), "refuse or same", "any"
    base, tip = None, None
    kind = src.pick(URDF_MUTATIONS)
    source: str | bytes
    if kind == "noise":
        source, expect = noise(src, text), "same"
    elif kind == "cut short":
        source = text[: src.int(0, text.rindex(">"))]
    elif kind == "garbage after the root":
        source = text + src.pick(("garbage<", "<robot name='x'/>", "x", "]]>", "&amp;", "<a>"))
    elif kind == "deep nesting":
        source, expect = _nesting(src, text), "refuse or same"
    elif kind == "mismatched tags":
        source = text.replace("</joint>", src.pick(("</link>", "</jointx>", "</robot>")), 1)
    elif kind == "billion laughs":
        source = _laughs(src, text)
    elif kind == "external entity":
        source = _external(src, text)
    elif kind == "other doctype":
        source = _other_doctype(src, text)
    elif kind == "duplicate name":
        source = _duplicate(src, text)
    elif kind == "missing attribute":
        source = _missing(src, text, n)
    elif kind == "dangling link":
        source = _dangling(src, text, n)
    elif kind == "bad number":
        visual = src.chance(20)  # no kinematics there, but read: any outcome, silently
        source = _bad_number(src, text, visual)
        expect = "any" if visual else "refuse"
    elif kind == "many roots":
        count = src.pick((1, 2, 5, 9, 1000)) if src.chance(97) else 200_000
        source = _loose_links(count, text)
        if src.chance(50):
            base, expect = "base_link", "same"
    elif kind == "wrong root":
        source = _wrong_root(src, text)
    elif kind == "bad bytes":
        source = _bad_bytes(src, text)
    else:
        source = _not_xml(src, text)
    if src.chance(20):  # other ends of the chain: any outcome but a crash
        base = src.pick((None, "base_link", "link1", f"link{n}", "tool", "nowhere", ""))
        tip = src.pick((None, "tool", "link1", f"link{n}", "base_link", "nowhere", ""))
        if expect == "same" and (base, tip) not in ((None, None), ("base_link", None)):
            expect = "any"
    if kind == "many roots":  # loose links are roots: a chain needs base= (or tip=) then
        if base is None and tip is None:
            expect = "refuse"
        elif (base, tip) != ("base_link", None):
            expect = "any"
    if src.chance(15) and kind not in ("not xml",):  # read from a file
        Path(path).write_bytes(source if isinstance(source, bytes) else source.encode("utf-8"))
        given: Any = path
    else:
        given = source
    shown = repr(source[:300] if len(source) < 2000 else source[:150] + source[-150:])
    describe = f"read_urdf({shown} [{len(source)} long], base={base!r}, tip={tip!r}): {kind}"
    clean = planarik.urdf.read.read_urdf(text)  # the file as written, before any mutation

    def call():
        return planarik.urdf.read.read_urdf(given, base, tip)

    def check(result):
        assert expect in ("same", "any", "refuse or same"), f"{kind} accepted"
        assert isinstance(result, planarik.PlanarArm), type(result)
        lengths = result.lengths
        assert result.n >= 2 and np.isfinite(lengths).all() and (lengths > 0).all(), lengths
        assert SECRET not in repr(result), "the secret file's content is in the result"
        if expect != "any":
            _same_arm(result, clean)
            _close_arm(clean, arm)

    def refused(error):
        assert expect in ("refuse", "any", "refuse or same"), f"legal {kind} refused"

    return Case(describe, call, check, refused)


def _same_arm(got: planarik.PlanarArm, clean: planarik.PlanarArm) -> None:
    """Bitwise the arm of the unmutated file: noise changes no number and no step."""
    assert got.lengths.tobytes() == clean.lengths.tobytes(), (got.lengths, clean.lengths)
    assert (got.limits is None) == (clean.limits is None), "limits"
    if got.limits is not None:
        assert got.limits.tobytes() == clean.limits.tobytes(), (got.limits, clean.limits)
    assert got.frame == clean.frame, (got.frame, clean.frame)


def _close_arm(got: planarik.PlanarArm, arm: planarik.PlanarArm) -> None:
    """The arm that wrote the file, to 1e-12 of its reach (lengths, height, base) or in radians
    (offsets, limits): reading adds a few roundings of the reach to each position."""
    reach = float(arm.lengths.sum())
    tol = 1e-12 * reach
    assert np.abs(got.lengths - arm.lengths).max() <= tol, (got.lengths, arm.lengths)
    assert (got.joint_signs == arm.joint_signs).all(), (got.joint_signs, arm.joint_signs)
    assert abs(got.height - arm.height) <= tol, (got.height, arm.height)
    assert np.abs(got.base_offset - arm.base_offset).max() <= tol, got.base_offset
    assert _turn(got.joint_offsets - arm.joint_offsets) <= 1e-12, got.joint_offsets
    free = np.tile([-np.inf, np.inf], (arm.n, 1))  # no limits: every joint free both ways
    want = free if arm.limits is None else arm.limits
    have = free if got.limits is None else got.limits
    assert np.array_equal(np.isinf(have), np.isinf(want)), have
    finite = np.isfinite(want)
    assert _turn(have[finite] - want[finite]) <= 1e-12, (have, want)


def _turn(diff: np.ndarray) -> float:
    """The largest of angle differences modulo 2 pi (-pi and pi are one offset, one limit)."""
    return float(np.abs(diff - 2 * math.pi * np.round(diff / (2 * math.pi))).max(initial=0))


URDF_MUTATIONS = (
    "noise",
    "cut short",
    "garbage after the root",
    "deep nesting",
    "mismatched tags",
    "billion laughs",
    "external entity",
    "other doctype",
    "duplicate name",
    "missing attribute",
    "dangling link",
    "bad number",
    "many roots",
    "wrong root",
    "bad bytes",
    "not xml",
)

# --- retime: degenerate plans ---------------------------------------------------------------------

GOOD_LIMITS = (1.0, 5e-324, 1e-310, 2.2250738585072014e-308, 1e-300, 1e300, 1.7976931348623157e308)
BAD_LIMITS = (0.0, -0.0, -1.0, math.nan, math.inf, -math.inf)
DEFAULT_ALLOW = (0, 1)
ALLOW = ((0, 1), (0, 1, 3), (0,), (1,), (3,), (), [0, 1], {0, 1, 3}, np.array([0, 1]))
BAD_ALLOW = ((0, 1, 2), (0, 7), "0,1", (True,), None, 3, (0.5,))
GOOD_DT = (5e-324, 1e-300, 1e-20, 1e-3, 0.01, 1.0, 2, 1e300, np.float64(0.25), np.float32(0.5))
BAD_DT = (0.0, -1.0, math.nan, math.inf, True, "fast", [0.1], -5e-324)
MAX_DT_SAMPLES = 10**5
"""A ``dt`` that would give between this many samples and retime's MAX_SAMPLES is not tried:
accepting it is right, but allocates up to gigabytes."""


def _limit(src: Source) -> float:
    kind = src.int(0, 9)
    if kind <= 5:
        return 10 ** (src.int(-300_000, 300_000) / 1000)  # 10**uniform(-300, 300)
    if kind <= 8:
        return src.pick(GOOD_LIMITS)
    return src.pick(BAD_LIMITS)


def _limits(src: Source, n: int) -> tuple[Any, np.ndarray | None]:
    """A limit as passed (a number or per joint), and the (n,) array it must mean; None if it
    must be refused."""
    if src.chance(50):
        value = _limit(src)
        passed: Any = value
        array = np.full(n, value)
    else:
        count = n if src.chance(95) else src.pick((n + 1, max(0, n - 1)))
        array = np.array([_limit(src) for _ in range(count)])
        passed = array if src.chance(50) else array.tolist()
        if count != n:
            return passed, None
    return passed, array if (np.isfinite(array) & (array > 0)).all() else None


def _start(src: Source, n: int) -> np.ndarray:
    kind = src.int(0, 3)
    if kind == 0:  # next to +-pi
        return np.array([src.pick((1, -1)) * (math.pi - 10.0 ** -src.int(1, 17)) for _ in range(n)])
    if kind == 1:  # huge multiples of 2 pi
        turns = src.pick((1, -1)) * 10 ** src.int(0, 15)
        return np.array([2 * math.pi * turns + _angle(src) for _ in range(n)])
    return np.array([_angle(src) for _ in range(n)])


def _step(src: Source, n: int) -> tuple[np.ndarray, int]:
    """A step between poses, and how many times it is taken."""
    kind = src.int(0, 9)
    if kind <= 2:  # an exact repeat, or a run of them
        return np.zeros(n), src.pick((1, 1, 2, 5))
    if kind <= 4:  # a near repeat: 1e-17 .. 1e-12 rad, on one joint or all
        size = 10 ** (src.int(-17_000, -12_000) / 1000)
        step = np.zeros(n)
        joints = range(n) if src.chance(50) else [src.int(0, n - 1)]
        for k in joints:
            step[k] = src.pick((1, -1)) * size
        return step, src.pick((1, 1, 3))
    if kind == 5:  # across pi, the short way round or not
        return np.array([src.pick((-1, 1)) * src.int(0, 6000) / 1000 for _ in range(n)]), 1
    return np.array([src.int(-500, 500) / 1000 for _ in range(n)]), 1


def _link_angles(src: Source, n: int) -> np.ndarray:
    m = src.pick((1, 2)) if src.chance(30) else src.int(3, 12)
    rows = [_start(src, n)]
    while len(rows) < m:
        step, times = _step(src, n)
        for _ in range(min(times, m - len(rows))):
            rows.append(rows[-1] + step)
    q = np.array(rows)
    if src.chance(5):  # a non-finite row in an array
        q[src.int(0, m - 1), src.int(0, n - 1)] = src.pick((math.nan, math.inf, -math.inf))
    return q


def _joint_angles(q: np.ndarray) -> np.ndarray:
    """theta_1 = q_1, theta_k = q_k - q_(k-1): independent of planarik.angles."""
    return np.concatenate([q[:, :1], q[:, 1:] - q[:, :-1]], axis=1)


def _textbook(d: float, v: float, a: float) -> float:
    """The fastest rest-to-rest motion of one joint over ``d`` within ``v`` and ``a`` (the
    trapezoid, or the triangle if ``v`` is not reached): a lower bound for any law."""
    # Each form overflows only where the bound itself is beyond DBL_MAX (a subnormal a, say).
    return d / v + v / a if d > v * (v / a) else 2 * math.sqrt(d) / math.sqrt(a)


@dataclass
class Timing:
    """One retime call: its arguments, and whether they must be refused."""

    plan: Any
    theta: np.ndarray  # the plan's joint angles (independent arithmetic)
    vmax: np.ndarray | None
    amax: np.ndarray | None
    passed: dict[str, Any]
    bad: list[str]

    def describe(self) -> str:
        q = getattr(self.plan, "link_angles", self.plan)
        shown = np.array2string(np.asarray(q), precision=17, threshold=100)
        status = getattr(self.plan, "status", None)
        kind = "Plan" if status is not None else "array"
        options = ", ".join(f"{k}={v!r}" for k, v in self.passed.items())
        bad = f" (bad: {', '.join(self.bad)})" if self.bad else ""
        return f"retime({kind} {shown}, status={status}, {options}){bad}"


def _timing_case(src: Source) -> Case:
    n = src.int(1, 5)
    q = _link_angles(src, n)
    m = q.shape[0]
    bad: list[str] = []
    plan: Any = q
    allow: Any = DEFAULT_ALLOW
    if src.chance(40):  # a Plan with a status mix
        status = np.array([src.pick((0, 0, 0, 1, 2, 3)) for _ in range(m)], dtype=np.uint8)
        q = q.copy()
        q[status == 2] = math.nan
        plan = Plan(
            np.ones(n), np.zeros((m, 2)), q, np.zeros((m, n + 1, 2)), np.zeros(m), status, "initial"
        )
        allow = src.pick(ALLOW)
        if src.chance(10):
            allow, bad = src.pick(BAD_ALLOW), ["allow_status"]
        elif not np.isin(status, list(allow)).all():
            bad.append("status not allowed")
    elif src.chance(10):
        allow, bad = src.pick(BAD_ALLOW), ["allow_status"]
    if not np.isfinite(q).all():
        bad.append("a row not finite")
    v_passed, vmax = _limits(src, n)
    a_passed, amax = _limits(src, n)
    bad += [name for name, x in (("max_velocity", vmax), ("max_acceleration", amax)) if x is None]
    passed = {"max_velocity": v_passed, "max_acceleration": a_passed}
    if allow is not DEFAULT_ALLOW:
        passed["allow_status"] = allow
    timing = Timing(plan, _joint_angles(q), vmax, amax, passed, bad)
    dt_kind = src.int(0, 9)  # 0-5: none; 6-7: relative to the duration; 8: absolute; 9: bad
    exponent = src.int(-4000, 1000) / 1000
    absolute = src.pick(GOOD_DT) if dt_kind == 8 else src.pick(BAD_DT)

    def follow(first):
        if dt_kind <= 5 or first.duration == 0:
            return None
        dt = first.duration * 10**exponent if dt_kind <= 7 else absolute
        dt_bad = [] if dt_kind <= 8 else ["dt"]
        count = math.inf
        if not dt_bad:
            with np.errstate(all="ignore"):
                count = (
                    math.floor(first.duration / float(dt)) + 1
                    if first.duration / dt < 1e300
                    else math.inf
                )
            if MAX_DT_SAMPLES < count <= planarik.timing.MAX_SAMPLES:
                return None
            if count > planarik.timing.MAX_SAMPLES:
                dt_bad = ["dt gives too many samples"]
        with_dt = Timing(plan, timing.theta, vmax, amax, {**passed, "dt": dt}, bad + dt_bad)
        return _retime_case(with_dt, first)

    return _retime_case(timing, None, follow)


def _retime_case(timing: Timing, first: Any, follow: Callable | None = None) -> Case:
    def call():
        return planarik.retime(timing.plan, **timing.passed)

    def refused(error):
        if timing.bad:
            assert isinstance(error, planarik.InvalidInputError), "refused, but not as bad input"
            return
        if error.arg in ("plan", "link_angles"):
            # Two poses not merged (farther than 64 ulps) but under 1e-7 of the motion apart
            # may be refused (retime's docstring): with margin on both sides.
            assert _has_unresolved_step(timing), "poses refused as too close, but are not"
            return
        if error.arg in ("max_velocity", "max_acceleration"):
            limits = timing.vmax if error.arg == "max_velocity" else timing.amax
            spread = math.log2(float(limits.max())) - math.log2(float(limits.min()))
            if spread > 199:  # per-joint limits over 2^200 apart (retime's docstring)
                return
        if type(error) is planarik.PlanarikError and "toppra found no time law" in str(error):
            # A known limit, not a pass: toppra finds no law for some feasible motions (a joint
            # that barely moves under a binding per-joint limit, fuzz/README.md "Known limits",
            # tests/test_fuzz_findings.py's strict xfail). It is still a PlanarikError, one line.
            KNOWN_LIMITS["toppra found no time law"] += 1
            return
        assert error.arg == "max_velocity", "good input refused"
        # v^2 / (a L) under about 2^-100 may be refused (retime's docstring): with margin.
        assert _speed_ratio_log2(timing) < -96, "limits refused as too far apart, but are not"

    def check(traj):
        assert not timing.bad, f"bad input accepted ({', '.join(timing.bad)})"
        _check_trajectory(timing, traj)
        if first is not None:
            _check_dt(timing, traj, first)

    return Case(timing.describe(), call, check, refused, follow)


KNOWN_LIMITS: collections.Counter = collections.Counter()
"""How often each known limit of planarik was met by a good input (not a finding)."""


def _has_unresolved_step(timing: Timing) -> bool:
    """Whether two poses retime keeps are closer than it resolves (1e-7 of the motion's length;
    2e-7 here): retime's documented merge, redone on the angles the short way, keeps a pose
    farther than 64 ulps of the motion's scale from the last one kept."""
    steps = np.diff(timing.theta, axis=0)
    steps = steps - 2 * math.pi * np.floor((steps + math.pi) / (2 * math.pi))  # the short way
    length = float(np.linalg.norm(steps, axis=1).sum())
    unwrapped = timing.theta[0] + np.concatenate([np.zeros((1, steps.shape[1])), steps.cumsum(0)])
    scale = max(float(np.abs(unwrapped).max()), length)
    merged = 64 * np.finfo(np.float64).eps * scale
    last = unwrapped[0]
    for pose in unwrapped[1:]:
        gap = float(np.linalg.norm(pose - last))
        if gap > merged:
            if gap < 2e-7 * length:
                return True
            last = pose
    return False


def _speed_ratio_log2(timing: Timing) -> float:
    steps = np.diff(timing.theta, axis=0)
    steps = steps - 2 * math.pi * np.floor((steps + math.pi) / (2 * math.pi))  # the short way
    length = float(np.linalg.norm(steps, axis=1).sum())
    if length == 0:
        return math.inf
    v, a = float(timing.vmax.min()), float(timing.amax.min())
    return 2 * math.log2(v) - math.log2(a) - math.log2(length)


def _check_trajectory(timing: Timing, traj: Any) -> None:
    theta, vmax, amax = timing.theta, timing.vmax, timing.amax
    m, n = theta.shape
    assert isinstance(traj, planarik.Trajectory), type(traj)
    t = traj.times
    assert t.dtype == np.float64 and t.ndim == 1 and t.size >= 1, (t.dtype, t.shape)
    assert t[0] == 0 and np.isfinite(t).all(), t[:5]
    assert (np.diff(t) > 0).all(), "sample times not strictly increasing"
    assert math.isfinite(traj.duration) and traj.duration == t[-1], traj.duration
    k = t.size
    for name in ("joint_angles", "joint_velocities", "joint_accelerations"):
        x = getattr(traj, name)
        assert x.shape == (k, n) and np.isfinite(x).all(), f"{name}: {x.shape}, not finite?"
    _within(traj.joint_velocities, traj.joint_accelerations, vmax, amax, "at the samples")
    assert (traj.joint_velocities[[0, -1]] == 0).all(), "not at rest at the ends"
    probe = np.union1d(np.linspace(0.0, traj.duration, 257), t)
    _, v, a = traj.at(probe)
    assert np.isfinite(v).all() and np.isfinite(a).all(), "the law is not finite"
    _within(v, a, vmax, amax, "between the samples")
    w = traj.waypoints
    assert w.dtype == np.int64 and w.shape == (m,), (w.dtype, w.shape)
    assert w[0] == 0 and w[-1] == k - 1 and (np.diff(w) >= 0).all(), f"waypoints {w}"
    got = traj.joint_angles[w]
    assert got[0].tobytes() == theta[0].tobytes(), "the first pose is not the plan's, exactly"
    # Poses merge into the previous kept one within 64 ulps of the largest angle or of the path
    # length (retime's docstring); unwrapping adds a multiple of 2 pi (a rounding more).
    steps = np.diff(theta, axis=0)
    steps -= 2 * math.pi * np.floor((steps + math.pi) / (2 * math.pi))
    scale = max(np.abs(theta).max(), np.abs(got).max(), np.linalg.norm(steps, axis=1).sum())
    tol = (64 + 16) * EPS * scale
    diff = got - theta
    off = np.abs(diff - 2 * math.pi * np.round(diff / (2 * math.pi))).max()
    assert off <= tol, f"a planned pose missed by {off:.3g} rad (tolerance {tol:.3g})"
    ends = traj.joint_angles[[0, -1]]
    moved = np.maximum(np.abs(ends[1] - ends[0]) - 8 * EPS * scale, 0.0)
    fastest = max(_textbook(float(d), float(vv), float(aa)) for d, vv, aa in zip(moved, vmax, amax))
    assert traj.duration >= fastest * (1 - 1e-12), (
        f"{traj.duration!r} s is faster than the textbook motion's {fastest!r} s"
    )


def _within(v: np.ndarray, a: np.ndarray, vmax: np.ndarray, amax: np.ndarray, where: str) -> None:
    over_v = float((np.abs(v) / vmax).max(initial=0))
    over_a = float((np.abs(a) / amax).max(initial=0))
    assert over_v <= 1, f"velocity {over_v!r} x its limit {where}"
    assert over_a <= 1, f"acceleration {over_a!r} x its limit {where}"


def _check_dt(timing: Timing, traj: Any, first: Any) -> None:
    dt = float(timing.passed["dt"])
    assert traj.duration == first.duration, (traj.duration, first.duration)
    assert traj.times[traj.waypoints].tobytes() == first.times[first.waypoints].tobytes()
    gap = float(np.diff(traj.times).max(initial=0))
    assert gap <= dt * (1 + 2e-9) + 4 * EPS * traj.duration, f"a gap of {gap!r} s, dt {dt!r}"


INPUT_CLASSES = ("urdf", "retime")


def make_case(src: Source, input_class: str | None = None) -> Case:
    """One call of ``input_class`` (picked by ``src`` if None), made from ``src``'s choices."""
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        chosen = input_class or src.pick(INPUT_CLASSES)
        return _urdf_case(src) if chosen == "urdf" else _timing_case(src)


# --- atheris --------------------------------------------------------------------------------------


def test_one_input(data: bytes) -> None:
    """atheris' entry: one input, one call, the property."""
    run_case(make_case(AtherisSource(data)))


def main(argv: list[str]) -> None:
    python_api.main(argv, test_one_input, CORPUS)


if __name__ == "__main__":
    main(sys.argv)
