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
    # A shell that starts the suite in the background (`cmd &` without job control) hands it
    # SIGINT ignored, and Python then installs no KeyboardInterrupt handler: install it here.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            pqrl.train("CartPole-v1", "softmax", episodes=100000, seed=2, depth=1, checkpoint=checkpoint,
                       callback=seen.append)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert seen and checkpoint.exists()
    # The interrupt lands after a batch: at most one batch past the last report.
    done = json.loads(checkpoint.read_text())["episodes_done"]
    assert seen[-1]["episodes_done"] <= done <= seen[-1]["episodes_done"] + 10 and done < 100000


# (pqrl train flags, pqrl.run_spec arguments) of the same run.
RUNS = [
    (["--env", "CartPole-v1", "--model", "softmax", "--depth", 1, "--episodes", 10, "--seed", 3],
     dict(env="CartPole-v1", model="softmax", depth=1, episodes=10, seed=3)),
    (["--env", "MountainCar-v0", "--model", "raw", "--depth", 2, "--episodes", 10, "--reward", "standard",
      "--batch-size", 5, "--lr", "phi=0.02", "--obs-scale", "none"],
     dict(env="MountainCar-v0", model="raw", depth=2, episodes=10, reward="standard", batch_size=5,
          learning_rates={"phi": 0.02}, observation_scale=[])),
    (["--env", "CognitiveRadio", "--model", "softmax", "--channels", 3, "--episodes", 4, "--seed", 9,
      "--gamma", 0.5, "--baseline", "on", "--checkpoint-every", 2],
     dict(env="CognitiveRadio", model="softmax", channels=3, episodes=4, seed=9, gamma=0.5, baseline=True,
          checkpoint_every=2)),
    (["--env", "SL-PQC", "--model", "softmax", "--episodes", 10, "--pqc-seed", 4, "--margin", 0.2,
      "--final-beta", 2.0, "--standardize-returns", "--amsgrad"],
     dict(env="SL-PQC", model="softmax", episodes=10, pqc_seed=4, margin=0.2, final_beta=2.0,
          standardize_returns=True, amsgrad=True)),
    (["--env", "CartPole-v1", "--model", "dnn", "--episodes", 10, "--hidden", "8,4", "--activation", "tanh",
      "--max-steps", 50],
     dict(env="CartPole-v1", model="dnn", episodes=10, hidden=[8, 4], activation="tanh", max_steps=50)),
    (["--env", "CartPole-v1", "--model", "softmax", "--depth", 1, "--episodes", 2, "--batch-size", 2,
      "--shots", 10],
     dict(env="CartPole-v1", model="softmax", depth=1, episodes=2, batch_size=2, shots=10)),
    (["--env", "CartPole-v1", "--model", "softmax", "--depth", 1, "--episodes", 10, "--fixed-lambda",
      "--fixed-weights"],
     dict(env="CartPole-v1", model="softmax", depth=1, episodes=10, fixed_lambda=True, fixed_weights=True)),
    (["--env", "Cliffwalk-PQC", "--model", "raw", "--episodes", 10, "--seed", 2],
     dict(env="Cliffwalk-PQC", model="raw", episodes=10, seed=2)),
    (["--env", "CartPole-v1", "--model", "raw", "--depth", 1, "--episodes", 2, "--batch-size", 2,
      "--noise", "depolarizing:0.01", "--trajectories", 2],
     dict(env="CartPole-v1", model="raw", depth=1, episodes=2, batch_size=2, noise={"depolarizing": 0.01},
          trajectories=2)),
]


@pytest.mark.parametrize("flags,kwargs", RUNS, ids=[r[1]["env"] + "-" + r[1]["model"] + ("-shots" if "shots" in r[1] else "-noise" if "noise" in r[1] else "") + ("-fixed" if "fixed_lambda" in r[1] else "") for r in RUNS])
def test_run_spec_is_the_cli_run_description(cli, tmp_path, flags, kwargs):
    cli("train", *flags, "--out", tmp_path / "run", "--quiet")
    want = json.loads((tmp_path / "run" / "run.json").read_text())
    spec = pqrl.run_spec(**kwargs)
    assert spec.to_dict() == want
    assert pqrl.RunSpec.from_dict(want) == spec and pqrl.RunSpec.from_checkpoint(tmp_path / "run" / "checkpoint.json") == spec
    # The spec alone reproduces the CLI's run: curve and parameters.
    result = pqrl.train(spec)
    want_returns, want_lengths = read_curve(tmp_path / "run" / "curve.csv")
    assert result["curve"]["return"].tolist() == want_returns.tolist()
    assert result["curve"]["length"].tolist() == want_lengths.tolist()
    assert result["parameters_by_group"] == json.loads((tmp_path / "run" / "params.json").read_text())


def test_paper_settings_are_tables_2_and_3():
    rows = {r["env"]: r for r in pqrl.paper_settings()}
    assert list(rows) == ["CartPole-v1", "MountainCar-v0", "Acrobot-v1", "SL-PQC", "Cliffwalk-PQC", "CognitiveRadio"]
    # Jerbi et al. (2021), Table 2 (learning rates [phi, w, lambda], gamma, final beta, batch size)
    # and Table 3 (baseline) of the SOFTMAX-PQC agents.
    mc = pqrl.paper_settings("MountainCar-v0")
    assert mc["learning_rates"] == {"phi": 0.01, "w": 0.1, "lambda": 0.01} and mc["final_beta"] == 1.5 and mc["baseline"]
    assert rows["CartPole-v1"]["batch_size"] == 10 and rows["CartPole-v1"]["gamma"] == 1.0
    assert rows["CognitiveRadio"]["batch_size"] == 1 and rows["CognitiveRadio"]["raw_preset"] is None
    assert rows["SL-PQC"]["raw_preset"] == "sl-pqc-raw"  # Fig. 9's RAW-PQC agents
    assert rows["Acrobot-v1"]["fixed_weights_preset"] == "acrobot-softmax-fixed-w"
    spec = pqrl.run_spec("Acrobot-v1", "softmax")
    assert spec.trainer["learning_rates"] == {"phi": 0.01, "theta": 0.01, "w": 0.1, "lambda": 0.1}  # theta shares phi's
    assert spec.trainer["baseline"] is True and spec.seed == 0
    with pytest.raises(ValueError, match="Pong-v5"):
        pqrl.paper_settings("Pong-v5")


def test_run_spec_rejects_bad_values_naming_them():
    with pytest.raises(ValueError, match="Pong-v5"):
        pqrl.run_spec("Pong-v5")
    with pytest.raises(ValueError, match="no RAW-PQC preset for CognitiveRadio"):
        pqrl.run_spec("CognitiveRadio", "raw")
    with pytest.raises(ValueError, match="MountainCar-v0 only"):
        pqrl.run_spec("CartPole-v1", reward="standard")
    with pytest.raises(ValueError, match="frobnicate"):
        pqrl.run_spec("CartPole-v1", "frobnicate")
    with pytest.raises(ValueError, match="seed -1"):
        pqrl.run_spec("CartPole-v1", seed=-1)
    doc = pqrl.run_spec("CartPole-v1").to_dict()
    del doc["seeds"]
    with pytest.raises(ValueError, match="seeds"):
        pqrl.RunSpec.from_dict(doc)
    with pytest.raises(TypeError, match="overrides"):
        pqrl.train(pqrl.run_spec("CartPole-v1"), gamma=0.5)


def test_a_python_checkpoint_resumes_in_the_cli_and_refuses_another_run(cli, tmp_path):
    whole = pqrl.train("CartPole-v1", "softmax", episodes=40, seed=6, depth=1)
    checkpoint = tmp_path / "run" / "checkpoint.json"
    checkpoint.parent.mkdir()
    stopped = pqrl.train("CartPole-v1", "softmax", episodes=40, seed=6, depth=1, checkpoint=checkpoint,
                         callback=lambda report: report["episodes_done"] < 20)
    assert not stopped["finished"] and len(stopped["curve"]["return"]) == 20
    cli("train", "--resume", tmp_path / "run", "--quiet")
    want_returns, _ = read_curve(tmp_path / "run" / "curve.csv")
    assert want_returns.tolist() == whole["curve"]["return"].tolist()
    with pytest.raises(ValueError, match="another run"):
        pqrl.train("CartPole-v1", "softmax", episodes=40, seed=7, depth=1, checkpoint=checkpoint)


def test_run_spec_refuses_an_exact_gradient_with_shots_or_noise():
    with pytest.raises(ValueError, match="'adjoint' \\(exact\\) cannot be combined with shots = 10"):
        pqrl.run_spec("CartPole-v1", shots=10, gradient="adjoint")
    with pytest.raises(ValueError, match="noise 'depolarizing:0.01'"):
        pqrl.run_spec("CartPole-v1", noise="depolarizing:0.01", gradient="adjoint")
    with pytest.raises(ValueError, match="shots 0 must be at least 1"):
        pqrl.run_spec("CartPole-v1", shots=0)
    with pytest.raises(ValueError, match="unknown channel"):
        pqrl.run_spec("CartPole-v1", noise="bitflip:0.1")
    spec = pqrl.run_spec("CartPole-v1", shots=100)
    assert spec.trainer["shots"] == 100 and spec.trainer["gradient"] == "parameter-shift"
    assert "shots" not in pqrl.run_spec("CartPole-v1").trainer


def test_fixed_lambda_keeps_the_encoding_weights_at_one():
    spec = pqrl.run_spec("CartPole-v1", depth=1, episodes=20, seed=3, fixed_lambda=True)
    assert spec.trainer["fixed_groups"] == ["lambda"] and "fixed_groups" not in pqrl.run_spec("CartPole-v1").trainer
    result = pqrl.train(spec)
    assert result["parameters_by_group"]["lambda"] == [1.0] * 8
    assert result["parameters_by_group"]["w"] != [1.0]
    with pytest.raises(ValueError, match="a RAW-PQC has no weights w"):
        pqrl.run_spec("CartPole-v1", "raw", fixed_weights=True)


def test_fused_simulator_is_recorded_and_trains_like_op_by_op():
    model = {
        "qubits": 8,
        "depth": 2,
        "topology": "circular",
        "trainable_entanglement": True,
        "kind": "softmax",
        "observables": [[{"z": [q], "weight": q}] for q in range(8)],
    }
    exact = pqrl.run_spec("CognitiveRadio", model, channels=8, episodes=10, seed=2)
    fused = pqrl.run_spec("CognitiveRadio", model, channels=8, episodes=10, seed=2, simulator="fused")
    assert "simulator" not in exact.trainer and fused.trainer["simulator"] == "fused"
    a, b = pqrl.train(exact), pqrl.train(fused)
    assert np.max(np.abs(np.array(a["parameters"]) - np.array(b["parameters"]))) < 1e-8
    with pytest.raises(ValueError, match="not to the dnn"):
        pqrl.run_spec("CognitiveRadio", "dnn", simulator="fused")
