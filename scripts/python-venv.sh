#!/usr/bin/env bash
# Make (or refresh) the virtual environment the Python tests run in, with everything they take
# from PyPI: pytest, numpy, dask[distributed], tqdm, matplotlib, nbclient, nbformat, ipykernel
# and casadi. Not the ep wheel itself: scripts/python-tests.sh builds and installs that.
#
#   scripts/python-venv.sh DIR
#
# PYTHON selects the interpreter (default python3, 3.9 or newer). CI runs this in the
# background while cargo builds, since it is mostly downloading and unpacking.
set -euo pipefail
venv="${1:?usage: scripts/python-venv.sh DIR}"
PYTHON="${PYTHON:-python3}"
[ -x "$venv/bin/python" ] || "$PYTHON" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
# Nothing pinned: the package must install with what PyPI serves today.
"$venv/bin/python" -m pip install --quiet pytest numpy "dask[distributed]" tqdm matplotlib \
    nbclient nbformat ipykernel casadi
