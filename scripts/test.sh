#!/usr/bin/env bash
# The whole test suite from a clean checkout: builds planarik into a virtual environment with
# the test extras, then runs the Rust tests and pytest (tests/ and the benchmarks as smoke tests).
# Usage: bash scripts/test.sh            (VENV=path to use another environment)
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${VENV:-.venv}

[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet ".[plot,test]"

cargo test --no-default-features

# pytest exits 5 when it collects nothing: that is a failure here, not a pass.
status=0
"$venv/bin/python" -m pytest "$@" || status=$?
if [ "$status" -eq 5 ]; then
  echo "pytest collected no tests" >&2
  exit 1
fi
exit "$status"
