"""Shared fixtures: the `pqrl` command line of the C++ build (the reference the Python
results are compared with) and the repository root."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _cli_path():
    candidates = [os.environ.get("PQRL_CLI"), ROOT / "build" / "examples" / "pqrl"]
    for c in candidates:
        if c and pathlib.Path(c).is_file() and os.access(c, os.X_OK):
            return str(c)
    return None


@pytest.fixture(scope="session")
def cli():
    """Runs `pqrl ARGS...` and returns its stdout; skips when the CLI is not built."""
    path = _cli_path()
    if path is None and os.environ.get("PQRL_CLI"):  # scripts/test.sh names it: never skip there
        pytest.fail(f"PQRL_CLI={os.environ['PQRL_CLI']} is not an executable")
    if path is None:
        pytest.skip("the pqrl command line is not built (build/examples/pqrl or $PQRL_CLI)")

    def run(*args):
        done = subprocess.run([path, *map(str, args)], check=True, capture_output=True, text=True)
        return done.stdout

    run.json = lambda *args: json.loads(run(*args))
    run.json_lines = lambda *args: [json.loads(line) for line in run(*args).splitlines() if line]
    return run


@pytest.fixture(scope="session")
def root():
    return ROOT


def gymnasium_or_skip():
    """The importable gymnasium (the real one or tests/gymnasium_standin); skips when there is
    none, unless PQRL_EXPECT_GYMNASIUM=1 (set by test_gymnasium_standin.py) makes that a failure."""
    try:
        import gymnasium
    except ImportError:
        if os.environ.get("PQRL_EXPECT_GYMNASIUM") == "1":
            pytest.fail("PQRL_EXPECT_GYMNASIUM=1 but gymnasium is not importable")
        pytest.skip("the gymnasium package is not installed (not packaged for Debian bookworm)")
    return gymnasium


def real_gymnasium_or_skip():
    """The real gymnasium package; skips without it or under the test-only stand-in."""
    gymnasium = gymnasium_or_skip()
    if getattr(gymnasium, "PQRL_TEST_STANDIN", False):
        pytest.skip("needs the real gymnasium package (the stand-in has no env_checker, vector, wrappers)")
    return gymnasium
