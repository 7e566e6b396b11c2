#!/usr/bin/env bash
# A long fuzz campaign of the declaration language, in release mode (each case held to 1 s and
# 256 MB): scripts/fuzz-declarations.sh [CASES] [SEED]. The bounded campaign of the test suite
# is the same test with 20,000 cases (tests/tests/declare/fuzz.rs).
set -euo pipefail
cd "$(dirname "$0")/.."
CASES="${1:-1000000}"
SEED="${2:-1}"
EP_FUZZ_CASES="$CASES" EP_FUZZ_SEED="$SEED" \
    cargo test --release -p ep-tests --test declare fuzz:: -- --nocapture
