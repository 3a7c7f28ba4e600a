"""Runs the Gymnasium code paths in CI: the Gymnasium tests, the environment contract and
the vector tests in a subprocess that imports tests/gymnasium_standin as `gymnasium` (a
test-only stand-in, see its README; the real package cannot be installed here)."""

import os
import pathlib
import re
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent


def test_gymnasium_code_paths_pass_against_the_standin():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(HERE / "gymnasium_standin"), env.get("PYTHONPATH", "")])
    env["PQRL_EXPECT_GYMNASIUM"] = "1"  # a gymnasium that fails to import fails, never skips
    files = ["test_gymnasium_paths.py", "test_env_contract.py", "test_vector.py"]
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rs", *files],
        cwd=HERE, env=env, capture_output=True, text=True, timeout=300,
    )
    out = done.stdout + done.stderr
    assert done.returncode == 0, out
    assert "gymnasium/__init__.py" not in out or "stand-in" in out
    passed = int(re.search(r"(\d+) passed", out).group(1))
    assert passed >= 100, out
    # Only the tests that need the real package skip (check_env, AsyncVectorEnv, SyncVectorEnv).
    skips = re.findall(r"SKIPPED \[\d+\] (\S+?):\d+: (.*)", out)
    assert skips and all("needs the real gymnasium" in why for _, why in skips), out
