"""The public API under a bounded fuzz (issue 9, item 5): any input gives a PlanarikError or a
correct result, nothing else.

The generator and the property are ``fuzz/python_api.py``'s (the atheris harness, which runs
longer; see its docstring); here Hypothesis makes the choices, so a failure shrinks and replays.
The ``ci`` profile's 200 examples per test run in a few seconds.
"""

from __future__ import annotations

import pytest
from fuzz_harness import hypothesis_source, load
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

api = load("python_api")


def _fuzz(data, function=None):
    source = hypothesis_source(api, data)
    if function is not None:  # pin the function: every test covers its own
        source.pick = _pinned(source.pick, function)
    case = api.make_case(source)
    api.run_case(case)


def _pinned(pick, function):
    def pick_pinned(options):
        return function if options is api.FUNCTIONS else pick(options)

    return pick_pinned


FUZZ = settings(suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@pytest.mark.parametrize("function", api.FUNCTIONS)
@FUZZ
@given(data=st.data())
def test_each_function_raises_a_planarik_error_or_is_correct(function, data):
    _fuzz(data, function)


def test_the_harness_knows_a_wrong_result_when_it_sees_one(monkeypatch):
    # The property itself is tested: a solver that misses its target is a finding.
    import numpy as np

    import planarik

    real = planarik.solve_batch

    def off_by_a_little(*args, **kwargs):
        q, status = real(*args, **kwargs)
        return q + 1e-9 * (status == 0)[:, None], status

    monkeypatch.setattr(planarik, "solve_batch", off_by_a_little)
    case = api.Case("solve_batch", lambda: None, api.Arg(np.ones(3), np.ones(3)))
    targets = np.array([[1.0, 2.0]])
    case.args = {"seeds": api.Arg(np.zeros(3), np.zeros(3)), "targets": api.Arg(targets, targets)}
    case.options = {"unreachable": "nan", "threads": None}
    case.call = api._caller(case)
    with pytest.raises(api.Finding, match="end effector off"):
        api.run_case(case)
    case.valid, case.why = False, ["pretend"]
    with pytest.raises(api.Finding, match="bad input accepted"):
        api.run_case(case)
