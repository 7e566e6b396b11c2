"""Shared fixtures: the `ep` program built by cargo, when there is one, for comparing the
Python package with the command line."""

import os
import pathlib
import shutil

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def find_ep_binary():
    """`$EP_BIN`, else the newest of the workspace's cargo builds (release or debug, under
    `$CARGO_TARGET_DIR` or `target/`), else `ep` on PATH; None if there is none."""
    if os.environ.get("EP_BIN"):
        return os.environ["EP_BIN"]
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    built = [target / profile / "ep" for profile in ("release", "debug")]
    built = [b for b in built if b.is_file() and os.access(b, os.X_OK)]
    if built:
        return str(max(built, key=lambda b: b.stat().st_mtime))
    return shutil.which("ep")


@pytest.fixture(scope="session")
def ep_binary():
    return find_ep_binary()
