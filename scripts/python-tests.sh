#!/usr/bin/env bash
# The Python package's tests: build and install ./ep-python into a fresh temporary virtual
# environment (pip, maturin and numpy from PyPI; the Rust build reuses the workspace's target
# directory), then run pytest on ep-python/tests. The venv is removed afterwards.
#
#   scripts/python-tests.sh [PYTEST ARGS...]
#
# PYTHON selects the interpreter (default python3, 3.9 or newer). The tests compare with the
# `ep` program (EP_BIN, else the one this script builds with cargo in target/release), and
# run the tour notebook (examples/python/tour.ipynb) headless with nbclient, checking that
# its figures were drawn. From PyPI besides: dask[distributed] (the pickling test on a local
# cluster), tqdm (progress bars), matplotlib (plots), nbclient, nbformat and ipykernel.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-python3}"
venv="$(mktemp -d "${TMPDIR:-/tmp}/ep-python-tests.XXXXXX")"
trap 'rm -rf "$venv"' EXIT
"$PYTHON" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
# Nothing pinned: the package must install with what PyPI serves today. maturin builds in the
# workspace's target directory (target/release, or $CARGO_TARGET_DIR), so a rebuild is warm.
"$venv/bin/python" -m pip install --quiet ./ep-python pytest numpy "dask[distributed]" tqdm matplotlib \
    nbclient nbformat ipykernel
if [ -z "${EP_BIN:-}" ]; then
    cargo build --quiet --release -p ep-cli --bin ep
    export EP_BIN="${CARGO_TARGET_DIR:-target}/release/ep"
fi
"$venv/bin/python" -m pytest ep-python/tests "$@"
# The tour notebook, executed as a reader would (a fresh kernel of this venv), cannot rot.
"$venv/bin/python" scripts/run-notebook.py examples/python/tour.ipynb
