#!/usr/bin/env bash
# ep against what users would pick instead, on one heavy top, in one run:
#   - SymPy-derived equations through lambdify, integrated with SciPy solve_ivp (DOP853);
#   - CasADi's generated C for the right-hand side and Jacobian, timed per call in a C harness;
#   - ep's generated rhs/jacobian per call, Dopri5 at the same tolerance, implicit midpoint.
# Prints one markdown table and writes it, with the machine and the command, to
# bench/anchors-results.md.
#
# Needs: Python >= 3.11 with venv and pip, a C compiler (`cc`), cargo; network access to PyPI
# (and crates.io for a first build). Works from any directory. Options:
#   --quick   fewer calls and repeats (a smoke test; the numbers are noisier)
# The generated C, the harness binaries and the anchors' JSON stay in bench/anchors/out.
set -euo pipefail

# Versions verified with this script (PyPI, Python 3.11).
SYMPY_VERSION=1.14.0
SCIPY_VERSION=1.17.1
NUMPY_VERSION=2.4.6
CASADI_VERSION=3.8.2

die() { echo "anchors: $*" >&2; exit 1; }

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
SRC="$HERE/anchors"
OUT="$SRC/out"
VENV="$HERE/.venv"
RESULTS="$HERE/anchors-results.md"

CALLS=10000000
REPEATS=7
RUNS=5
ROUNDS=3
for arg in "$@"; do
    case "$arg" in
        --quick) CALLS=1000000; REPEATS=3; RUNS=2; ROUNDS=1 ;;
        *) die "unknown option '$arg' (expected --quick)" ;;
    esac
done

PYTHON="${PYTHON:-python3}"
command -v "$PYTHON" >/dev/null 2>&1 || die "'$PYTHON' not found (need Python >= 3.11; set PYTHON=...)"
"$PYTHON" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else 1)' \
    || die "need Python >= 3.11 (scipy $SCIPY_VERSION), found $("$PYTHON" --version 2>&1)"
command -v cc >/dev/null 2>&1 || die "no C compiler 'cc' on PATH (needed to compile CasADi's generated C)"
command -v cargo >/dev/null 2>&1 || die "cargo not found on PATH"

# 1. The virtual environment and the anchors' packages.
if [ ! -x "$VENV/bin/python" ]; then
    echo "anchors: creating $VENV" >&2
    "$PYTHON" -m venv "$VENV" || die "could not create a virtual environment at $VENV (is python3-venv installed?)"
fi
PY="$VENV/bin/python"
want="sympy==$SYMPY_VERSION scipy==$SCIPY_VERSION numpy==$NUMPY_VERSION casadi==$CASADI_VERSION"
have_all() {
    "$PY" - "$SYMPY_VERSION" "$SCIPY_VERSION" "$NUMPY_VERSION" "$CASADI_VERSION" <<'EOF' >/dev/null 2>&1
import sys
from importlib.metadata import version
want = dict(zip(["sympy", "scipy", "numpy", "casadi"], sys.argv[1:]))
sys.exit(0 if all(version(k) == v for k, v in want.items()) else 1)
EOF
}
if ! have_all; then
    echo "anchors: installing $want" >&2
    # shellcheck disable=SC2086  # word splitting of $want is intended
    if ! "$PY" -m pip install --disable-pip-version-check --quiet --retries 2 --timeout 30 $want \
        >"$VENV/pip.log" 2>&1; then
        die "could not install sympy/scipy/numpy/casadi from PyPI (is the registry reachable? log: $VENV/pip.log)"
    fi
fi

mkdir -p "$OUT"
rm -f "$OUT"/*.json

# 2. ep: build first (a cold build takes minutes; nothing is timed while it runs).
echo "anchors: building anchor_ep (release)" >&2
(cd "$ROOT" && cargo build --release --quiet -p ep-bench --bin anchor_ep) \
    || die "cargo build of anchor_ep failed"

# 3. CasADi: generate C, compile with the harness, time per call.
echo "anchors: CasADi code generation" >&2
"$PY" "$SRC/casadi_codegen.py" "$OUT" || die "CasADi code generation failed"
# Same optimization level as Rust's release profile (opt-level 3), and, like it, no
# target-cpu=native: both sides compile for the baseline x86-64 (SSE2) target. A second build
# with -march=native is reported for information only.
CFLAGS_FAIR="-O3"
CFLAGS_NATIVE="-O3 -march=native"
build_harness() {  # $1 = output binary, rest = flags
    local bin="$1"; shift
    # shellcheck disable=SC2068  # flags are split on purpose
    cc $@ -std=c99 -I"$OUT" -o "$bin" "$SRC/harness.c" "$OUT/anchors_casadi.c" -lm
}
build_harness "$OUT/harness" $CFLAGS_FAIR || die "compiling the CasADi harness failed"
build_harness "$OUT/harness_native" $CFLAGS_NATIVE || die "compiling the CasADi harness (-march=native) failed"

# 4. Per-call timings, CasADi and ep interleaved over $ROUNDS rounds (the table keeps each
# function's best), so that a burst of load on a shared machine does not favour one side.
for round in $(seq 1 "$ROUNDS"); do
    echo "anchors: per-call timings, round $round of $ROUNDS (CasADi cc $CFLAGS_FAIR, ep)" >&2
    "$OUT/harness" "$CALLS" "$REPEATS" "cc $CFLAGS_FAIR" >"$OUT/casadi.$round.json" \
        || die "CasADi harness failed"
    "$OUT/harness_native" "$CALLS" "$REPEATS" "cc $CFLAGS_NATIVE" >"$OUT/casadi_native.$round.json" \
        || die "CasADi harness (-march=native) failed"
    (cd "$ROOT" && cargo run --release --quiet -p ep-bench --bin anchor_ep -- \
        --calls "$CALLS" --repeats "$REPEATS" --per-call-only) >"$OUT/ep_per_call.$round.json" \
        || die "anchor_ep failed"
done

# 5. ep's integrations (and one more per-call pass).
echo "anchors: ep integrations" >&2
(cd "$ROOT" && cargo run --release --quiet -p ep-bench --bin anchor_ep -- \
    --calls "$CALLS" --repeats "$REPEATS" --runs "$RUNS") >"$OUT/ep.json" || die "anchor_ep failed"

# 6. SymPy + SciPy.
echo "anchors: SymPy derivation and SciPy solve_ivp" >&2
"$PY" "$SRC/sympy_scipy.py" --runs "$RUNS" >"$OUT/scipy.json" || die "the SymPy/SciPy anchor failed"

# 7. The table.
"$PY" "$SRC/table.py" --out "$OUT" --results "$RESULTS" \
    --command "bench/anchors.sh${*:+ $*}" || die "building the table failed"
echo "anchors: written to $RESULTS" >&2
