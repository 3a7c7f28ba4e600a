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
