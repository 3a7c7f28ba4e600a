"""pqrl.train and pqrl.separation give the command line's numbers; Ctrl-C
(KeyboardInterrupt) keeps the checkpoint, and resuming ends where the whole run does."""

import csv
import json

import numpy as np
import pytest

import pqrl


def read_curve(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return np.array([float(r["return"]) for r in rows]), np.array([int(r["length"]) for r in rows])


@pytest.mark.parametrize("env_id,model,depth", [("CartPole-v1", "softmax", 1), ("MountainCar-v0", "raw", 4)])
def test_train_gives_the_cli_curve(cli, tmp_path, env_id, model, depth):
    cli("train", "--env", env_id, "--model", model, "--depth", depth, "--episodes", 20, "--seed", 3,
        "--out", tmp_path / "run", "--quiet")
    want_returns, want_lengths = read_curve(tmp_path / "run" / "curve.csv")
    result = pqrl.train(env_id, model, episodes=20, seed=3, depth=depth)
    assert result["curve"]["return"].tolist() == want_returns.tolist()
    assert result["curve"]["length"].tolist() == want_lengths.tolist()
    assert result["parameters"].shape == (pqrl.PqcPolicy(f"{env_id.split('-')[0].lower()}-{model}", depth=depth).num_parameters,)


def test_keyboard_interrupt_keeps_the_checkpoint_and_resume_finishes_the_run(tmp_path):
    whole = pqrl.train("CartPole-v1", "softmax", episodes=40, seed=5, depth=1)
    checkpoint = tmp_path / "checkpoint.json"
    reports = []

    def interrupt_after_two(report):
        reports.append(report)
        if len(reports) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        pqrl.train("CartPole-v1", "softmax", episodes=40, seed=5, depth=1, checkpoint=checkpoint,
                   callback=interrupt_after_two)
    assert reports[-1]["episodes_done"] == 20 and checkpoint.exists()
    resumed = pqrl.train("CartPole-v1", "softmax", episodes=40, seed=5, depth=1, checkpoint=checkpoint)
    assert resumed["curve"]["return"].tolist() == whole["curve"]["return"].tolist()
    assert resumed["parameters"].tobytes() == whole["parameters"].tobytes()


def strip_times(cells):
    out = []
    for c in cells:
        c = {k: v for k, v in c.items() if k != "timing"}  # wall-clock seconds differ run to run
        out.append(json.dumps(c, sort_keys=True))
    return sorted(out)


def test_separation_gives_the_cli_results(cli, tmp_path):
    config = {"bits": [8], "envs": ["sl", "deterministic"], "agents": ["random", "tabular", "quantum"], "seeds": 1}
    cli("separation", "--bits", 8, "--envs", "sl,deterministic", "--agents", "random,tabular,quantum",
        "--seeds", 1, "--out", tmp_path / "cli", "--quiet")
    want = json.loads((tmp_path / "cli" / "results.json").read_text())
    progress = []
    got = pqrl.separation(config, out=tmp_path / "py", callback=progress.append)
    assert progress[-1]["done"] == progress[-1]["cells"] == 6
    assert strip_times(got["cells"]) == strip_times(want["cells"])


def test_ctrl_c_interrupts_training_between_batches(tmp_path):
    import os
    import signal
    import threading

    checkpoint = tmp_path / "checkpoint.json"
    seen = []
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            pqrl.train("CartPole-v1", "softmax", episodes=100000, seed=2, depth=1, checkpoint=checkpoint,
                       callback=seen.append)
    finally:
        timer.cancel()
    assert seen and checkpoint.exists()
    # The interrupt lands after a batch: at most one batch past the last report.
    done = json.loads(checkpoint.read_text())["episodes_done"]
    assert seen[-1]["episodes_done"] <= done <= seen[-1]["episodes_done"] + 10 and done < 100000
