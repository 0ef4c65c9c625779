"""The command line the tests compare with: the binary `cargo test` built (or `$CDPR_BIN`)."""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def binary():
    """The `cdpr` binary's path; fails the test, saying what to do, when it is not built."""
    path = os.environ.get("CDPR_BIN", str(REPO / "target" / "debug" / "cdpr"))
    if not pathlib.Path(path).exists():
        pytest.fail(f"build the cdpr binary first (cargo build), or set CDPR_BIN; not found: {path}")
    return path


def run(*args):
    """`cdpr ARGS...` run to its end: the completed process (text stdout and stderr)."""
    return subprocess.run([binary(), *args], capture_output=True, text=True)


def cdpr_json(*args):
    """The JSON document `cdpr ARGS...` prints; the command must succeed."""
    out = run(*args)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)
