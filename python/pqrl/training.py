"""Training (REINFORCE on a PQC policy) and the separation experiment, from Python.

Both run in C++ one batch (one cell) per call, so Python gets control between calls: an
optional callback sees progress, and Ctrl-C raises KeyboardInterrupt after the current
batch (cell), with the checkpoint (the experiment's finished cells) kept on disk.
"""

from __future__ import annotations

import json
import math
import os
import tempfile

import numpy as np

from . import _pqrl

__all__ = ["train", "separation", "TRAIN_DEFAULTS"]

_PI = math.pi

# The defaults of `pqrl train` per environment (the paper's Tables 2-3: presets, learning
# rates [phi, w, lambda], gamma, final beta, batch size, baseline; our input scaling), as in
# examples/pqrl/train_commands.cpp, so pqrl.train gives the CLI's numbers.
TRAIN_DEFAULTS = {
    "CartPole-v1": ("cartpole-softmax", "cartpole-raw", 0.01, 0.1, 0.1, 1.0, 1.0, 10, False, [2.4, 2.5, 0.21, 2.5]),
    "MountainCar-v0": ("mountaincar-softmax", "mountaincar-raw", 0.01, 0.1, 0.01, 1.0, 1.5, 10, True, [1.2, 0.07]),
    "Acrobot-v1": ("acrobot-softmax", "acrobot-raw", 0.01, 0.1, 0.1, 1.0, 1.0, 10, True, [1, 1, 1, 1, 4 * _PI, 9 * _PI]),
    "SL-PQC": ("sl-pqc-softmax", "", 0.01, 0.1, 0.01, 0.9, 1.0, 10, False, []),
    "Cliffwalk-PQC": ("cliffwalk-pqc-softmax", "", 0.01, 0.1, 0.1, 0.9, 1.0, 10, False, []),
    "CognitiveRadio": ("cognitive-radio-softmax", "", 0.01, 0.1, 0.1, 0.9, 1.0, 1, False, []),
}


def _resolve_model(env_id, model, depth, qubits, d):
    if model in ("softmax", "raw"):
        preset = d[0] if model == "softmax" else d[1]
        if not preset:
            raise ValueError(f"train: the paper has no RAW-PQC preset for {env_id}")
    elif model in _pqrl.preset_names():
        preset = model
    elif isinstance(model, dict):
        return json.dumps(model)
    elif os.path.exists(model):
        with open(model, encoding="utf-8") as f:
            return f.read()
    else:
        raise ValueError(f"train: model '{model}' is neither softmax, raw, a preset nor a model file")
    return _pqrl.preset_model_json(preset, depth, qubits if preset == "cognitive-radio-softmax" else 0)


def train(
    env_id,
    model="softmax",
    episodes=1000,
    seed=0,
    *,
    depth=0,
    qubits=0,
    batch_size=None,
    gamma=None,
    final_beta=None,
    baseline=None,
    standardize_returns=False,
    learning_rates=None,
    observation_scale=None,
    threads=1,
    checkpoint=None,
    checkpoint_every=10,
    callback=None,
    env_options=None,
):
    """REINFORCE with a PQC policy on `env_id`, with `pqrl train`'s defaults for it.

    Seeds as the CLI: the policy is initialised from derive_seed(seed, 0), the trainer driven
    by derive_seed(seed, 1). ``checkpoint`` (a path) is written every ``checkpoint_every``
    batches, at the end and on KeyboardInterrupt; if it exists, training resumes from it.
    ``callback(report)`` is called after each batch with {episodes_done, episodes_total,
    mean_last_10, wall_seconds}; returning False stops early.

    Returns {"curve": {episode, return, length, mean_last_10, beta, wall_seconds arrays},
    "parameters": final flat parameters, "beta": final beta, "config": the trainer config}.
    """
    if env_id not in TRAIN_DEFAULTS:
        raise ValueError(f"train: unknown environment '{env_id}' (one of {', '.join(TRAIN_DEFAULTS)})")
    d = TRAIN_DEFAULTS[env_id]
    options = dict(env_options or {})
    if env_id == "MountainCar-v0":
        options.setdefault("mountain_car_reward", "height")  # the CLI trains on the paper's reward
    if env_id == "CognitiveRadio":
        qubits = qubits or 2
        options["num_channels"] = qubits
    model_json = _resolve_model(env_id, model, depth, qubits, d)
    m = json.loads(model_json)
    has_beta = m.get("kind") == "softmax"
    groups = [name for name, _, size in _pqrl.CorePqcPolicy(model_json, None, 0)._groups if size > 0]
    rates = {}
    for g in groups:
        if g in ("phi", "theta"):
            rates[g] = d[2]
        elif g == "lambda":
            rates[g] = d[4]
        elif g == "w":
            rates[g] = d[3]
    rates.update(learning_rates or {})
    config = json.loads(_pqrl.default_trainer_config_json())
    config.update(
        episodes=int(episodes),
        batch_size=int(batch_size if batch_size is not None else d[7]),
        gamma=float(gamma if gamma is not None else d[5]),
        final_beta=float(final_beta if final_beta is not None else d[6]) if has_beta else 1.0,
        baseline=bool(baseline if baseline is not None else d[8]),
        standardize_returns=bool(standardize_returns),
        learning_rates=rates,
        observation_scale=list(observation_scale if observation_scale is not None else d[9]),
        seed=_pqrl.derive_seed(int(seed), 1),
    )
    trainer = _pqrl.CoreTrainer(
        env_id, options, model_json, _pqrl.derive_seed(int(seed), 0), json.dumps(config), int(threads)
    )
    run = json.dumps({"env": env_id, "env_options": options, "seed": int(seed), "source": "python"})
    if checkpoint is not None and os.path.exists(checkpoint):
        with open(checkpoint, encoding="utf-8") as f:
            trainer.restore(f.read())

    def save():
        if checkpoint is None:
            return
        tmp = f"{checkpoint}.tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(trainer.checkpoint_json(run))
        os.replace(tmp, checkpoint)

    batches = 0
    try:
        while not trainer.finished:
            report = trainer.train_batch()
            batches += 1
            if checkpoint is not None and batches % checkpoint_every == 0:
                save()
            if callback is not None and callback(report) is False:
                break
    except KeyboardInterrupt:
        save()
        raise
    save()
    return {
        "curve": trainer.curve(),
        "parameters": trainer.parameters,
        "beta": trainer.beta,
        "config": config,
    }


def separation(config=None, out=None, jobs=1, callback=None):
    """The separation experiment (``pqrl separation``): `config` is a dict of the fields to
    change in the embedded default (e.g. {"bits": [8], "seeds": 1}); cells are written into
    `out` (a temporary folder if None) and a rerun resumes there. ``callback(progress)`` gets
    {cells, done} after each cell. Returns the results document (the CLI's results.json) as a
    dict. KeyboardInterrupt stops after the current cell; finished cells stay in `out`.
    """
    full = json.loads(_pqrl.default_experiment_config_json())
    for key, value in (config or {}).items():
        if isinstance(value, dict) and isinstance(full.get(key), dict):
            full[key].update(value)
        else:
            full[key] = value
    text = json.dumps(full)
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="pqrl-separation-")
        out = tmp.name
    try:
        while True:
            s = _pqrl.separation_step(text, str(out), int(jobs), "")
            if callback is not None:
                callback({"cells": s["cells"], "done": s["reused"] + s["ran"]})
            if s["complete"]:
                break
        with open(os.path.join(out, "results.json"), encoding="utf-8") as f:
            return json.load(f)
    finally:
        if tmp is not None:
            tmp.cleanup()
