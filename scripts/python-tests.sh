#!/usr/bin/env bash
# The Python package's tests: build and install ./ep-python into a fresh temporary virtual
# environment (pip, maturin, numpy and casadi from PyPI; the Rust build reuses the workspace's
# target directory), then run pytest on ep-python/tests and the optimal-control example
# examples/python/slew.py (CasADi + IPOPT on ep's exported dynamics; it needs a C compiler,
# `cc` or $CC, which the exports are compiled with). The venv is removed afterwards.
#
#   scripts/python-tests.sh [PYTEST ARGS...]
#
# PYTHON selects the interpreter (default python3, 3.9 or newer). The tests compare with the
# `ep` program when cargo has built one (target/{release,debug}/ep, or EP_BIN).
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-python3}"
venv="$(mktemp -d "${TMPDIR:-/tmp}/ep-python-tests.XXXXXX")"
trap 'rm -rf "$venv"' EXIT
"$PYTHON" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
# Nothing pinned: the package must install with what PyPI serves today. maturin builds in the
# workspace's target directory (target/release, or $CARGO_TARGET_DIR), so a rebuild is warm.
"$venv/bin/python" -m pip install --quiet ./ep-python pytest numpy casadi
"$venv/bin/python" -m pytest ep-python/tests "$@"
"$venv/bin/python" examples/python/slew.py
