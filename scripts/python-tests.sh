#!/usr/bin/env bash
# The Python package's tests: build and install ./ep-python into a fresh temporary virtual
# environment (scripts/python-venv.sh: pytest, numpy, casadi and the rest from PyPI; the Rust
# build reuses the workspace's target directory), then run pytest on ep-python/tests, the
# tour notebook and the optimal-control example examples/python/slew.py (CasADi + IPOPT on ep's exported dynamics; it needs a C compiler,
# `cc` or $CC, which the exports are compiled with). The venv is removed afterwards.
#
#   scripts/python-tests.sh [PYTEST ARGS...]
#
# PYTHON selects the interpreter (default python3, 3.9 or newer); EP_VENV=DIR keeps the
# virtual environment in DIR (made there if missing) for the next run instead of removing it.
# The tests compare with the `ep` program (EP_BIN, else cargo's newest build of it, which
# this script makes if there is none), and the tour notebook (examples/python/tour.ipynb)
# runs headless with nbclient, its figures checked. From PyPI besides: dask[distributed] (the
# pickling test on a local cluster), tqdm (progress bars), matplotlib (plots), nbclient,
# nbformat and ipykernel (the notebook's kernel).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -n "${EP_VENV:-}" ]; then
    venv="$EP_VENV"
else
    venv="$(mktemp -d "${TMPDIR:-/tmp}/ep-python-tests.XXXXXX")"
    trap 'rm -rf "$venv"' EXIT
fi
# The interpreter and the PyPI packages (already there, this takes a few seconds).
scripts/python-venv.sh "$venv"
# Reinstalled every time, so that a kept venv (EP_VENV) gets this tree's build. Built with the
# dev profile (maturin's `--profile dev`; EP_WHEEL_PROFILE=release for a user's build), whose
# settings the test profile shares (root Cargo.toml), so that after `cargo test --workspace`
# only the crates whose features differ in the package's own build are compiled again, not the
# whole tree at opt-level 3 (in CI that was 6 of its 29 minutes).
MATURIN_PEP517_ARGS="--profile ${EP_WHEEL_PROFILE:-dev}" \
    "$venv/bin/python" -m pip install --quiet --force-reinstall --no-deps ./ep-python
# The `ep` program the tests compare with: EP_BIN, else a build cargo made already (CI's
# `cargo test --workspace` leaves target/debug/ep), else a build made here.
target="${CARGO_TARGET_DIR:-target}"
if [ -z "${EP_BIN:-}" ] && [ ! -x "$target/debug/ep" ]; then
    cargo build --quiet -p ep-cli --bin ep
fi
"$venv/bin/python" -m pytest ep-python/tests "$@"
# The tour notebook, executed as a reader would (a fresh kernel of this venv), cannot rot.
"$venv/bin/python" scripts/run-notebook.py examples/python/tour.ipynb
# The optimal-control example: ep's exported dynamics in CasADi against CasADi's own.
"$venv/bin/python" examples/python/slew.py
