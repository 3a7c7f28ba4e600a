"""Training (REINFORCE on a PQC or DNN policy) and the separation experiment, from Python.

A training run is a :class:`RunSpec`, learners/rl/run_spec.hpp's run specification: the
paper's settings (Tables 2-3) are defined once, in C++, for `pqrl train`, the C++ library
and this package. Python gets control between batches (the trainer's batch hook) and between
cells of the experiment: an optional callback sees progress, and Ctrl-C raises
KeyboardInterrupt after the current batch (cell), with the checkpoint (the experiment's
finished cells) kept on disk.
"""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Callable, Sequence

from . import _pqrl

__all__ = ["RunSpec", "paper_settings", "run_spec", "train", "separation"]


def paper_settings(env: str | None = None) -> dict[str, Any] | list[dict[str, Any]]:
    """The paper's settings (Tables 2-3) of `env`, or a list of every environment's: presets
    (softmax_preset, raw_preset or None), learning_rates {phi, w, lambda}, gamma, final_beta,
    batch_size, baseline, observation_scale. The table is learners/rl/run_spec.hpp's, the one
    `pqrl train` and the C++ library use. Raises ValueError naming an unknown environment."""
    rows = json.loads(_pqrl.paper_settings_json())
    if env is None:
        return rows
    for row in rows:
        if row["env"] == env:
            return row
    raise ValueError(f"paper_settings: unknown environment '{env}' (one of {', '.join(r['env'] for r in rows)})")


class RunSpec:
    """Everything that fixes a training run's results (learners/rl/run_spec.hpp's RunSpec):
    environment, model, trainer configuration, seeds, checkpoint cadence.

    Its dict form (:meth:`to_dict`, :meth:`from_dict`) is the run description of format
    ``pqrl-train-run-1``: the CLI's ``run.json`` and the ``"run"`` object of every
    checkpoint, so a spec moves between Python, ``pqrl train`` and C++ unchanged. Build one
    with :func:`run_spec` (the paper's settings plus overrides); a dict is checked by the C++
    reader (ValueError naming the bad field).
    """

    __slots__ = ("_doc",)

    def __init__(self, doc: dict[str, Any] | RunSpec) -> None:
        if isinstance(doc, RunSpec):
            doc = doc._doc
        self._doc = json.loads(_pqrl.normalize_run_spec_json(json.dumps(doc)))

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> RunSpec:
        """The spec of a run description dict (e.g. a run.json or a checkpoint's "run")."""
        return cls(doc)

    @classmethod
    def from_checkpoint(cls, path: str | os.PathLike) -> RunSpec:
        """The spec stored in a checkpoint file (Python's or `pqrl train`'s)."""
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        if not isinstance(doc, dict) or "run" not in doc:
            raise ValueError(f"{path}: not a pqrl train checkpoint (no \"run\")")
        return cls(doc["run"])

    def to_dict(self) -> dict[str, Any]:
        """The run description (a fresh dict, JSON-ready)."""
        return json.loads(json.dumps(self._doc))

    @property
    def env(self) -> dict[str, Any]:
        """The environment: {"id", and the options that apply: reward, max_steps, pqc_seed, margin, channels}."""
        return self.to_dict()["env"]

    @property
    def model(self) -> dict[str, Any]:
        """The policy: {"type": "pqc", "preset", "model"} or {"type": "dnn", "hidden", "activation"}."""
        return self.to_dict()["model"]

    @property
    def trainer(self) -> dict[str, Any]:
        """The trainer configuration (episodes, batch_size, gamma, final_beta, learning_rates, seed, ...)."""
        return self.to_dict()["trainer"]

    @property
    def seed(self) -> int:
        """The run's seed S (policy initialisation from derive_seed(S, 0), trainer from derive_seed(S, 1))."""
        return self._doc["seeds"]["seed"]

    @property
    def checkpoint_every_batches(self) -> int:
        """Checkpoint cadence in batches."""
        return self._doc["checkpoint_every_batches"]

    def __eq__(self, other):
        return isinstance(other, RunSpec) and self._doc == other._doc

    def __repr__(self):
        model = self._doc["model"].get("preset") or self._doc["model"]["type"]
        return f"RunSpec({self._doc['env']['id']}, {model}, episodes={self._doc['trainer']['episodes']}, seed={self.seed})"


_ENV_OPTION_NAMES = {
    "mountain_car_reward": "reward",
    "max_steps": "max_steps",
    "pqc_seed": "pqc_seed",
    "margin": "margin",
    "num_channels": "channels",
}


def run_spec(
    env: str,
    model: str | os.PathLike | dict[str, Any] = "softmax",
    episodes: int = 1000,
    seed: int = 0,
    *,
    depth: int = 0,
    channels: int | None = None,
    batch_size: int | None = None,
    gamma: float | None = None,
    final_beta: float | None = None,
    baseline: bool | None = None,
    learning_rates: dict[str, float] | None = None,
    observation_scale: Sequence[float] | None = None,
    standardize_returns: bool = False,
    amsgrad: bool = False,
    reward: str | None = None,
    max_steps: int | None = None,
    pqc_seed: int = 0,
    margin: float | None = None,
    hidden: Sequence[int] = (16, 16, 16, 16),
    activation: str = "relu",
    checkpoint_every: int = 10,
    shots: int | None = None,
    noise: str | dict[str, float] | None = None,
    trajectories: int | None = None,
    gradient: str | None = None,
    fixed_lambda: bool = False,
    fixed_weights: bool = False,
    simulator: str = "op-by-op",
) -> RunSpec:
    """The :class:`RunSpec` of the paper's settings for `env` and `model` (learners/rl's
    paper_run_spec, as `pqrl train` resolves its flags), with these overrides.

    `model`: "softmax" or "raw" (the environment's preset of that kind), "dnn", a preset name
    (pqrl.preset_names()), a PQC model dict or a model file path. Every override left None
    takes the paper's value; ``observation_scale=[]`` turns the scaling off. ``channels``
    (CognitiveRadio, default 2), ``reward`` (MountainCar-v0: "height", the default, or
    "standard"), ``pqc_seed``/``margin`` (SL-PQC, Cliffwalk-PQC), ``hidden``/``activation``
    (dnn). ``shots`` (R >= 1: the policy and its parameter-shift gradient estimated from R
    measurements of every circuit), ``noise`` (a spec string such as "depolarizing:0.01" or a
    dict {"depolarizing": 0.01, ...}; the policy then runs on the trajectory simulator) and
    ``trajectories`` (under noise without shots) imply ``gradient="parameter-shift"``;
    ``gradient="adjoint"`` together with shots or noise is refused. ``fixed_lambda`` (PQC)
    and ``fixed_weights`` (SOFTMAX-PQC) keep the encoding weights lambda or the observable
    weights w at their initial value 1 (Sec. 3.2, `pqrl train --fixed-lambda/--fixed-weights`;
    on Acrobot-v1 "softmax" with fixed weights is the preset acrobot-softmax-fixed-w).
    ``simulator="fused"`` (PQC) runs the circuits of 8 qubits and more as the Euler pass
    (`pqrl train --simulator fused`: faster, equal to "op-by-op" to rounding, not bit for bit).
    Raises ValueError naming
    a bad value (unknown environment or model, an option for another environment).

    >>> spec = run_spec("CartPole-v1", "softmax", episodes=200, seed=1)
    >>> spec.trainer["batch_size"], spec.trainer["learning_rates"]["w"]
    (10, 0.1)
    """
    for name, value in (("seed", seed), ("pqc_seed", pqc_seed)):
        if not 0 <= int(value) < 1 << 64:
            raise ValueError(f"run_spec: {name} {value} outside [0, 2**64)")
    request = {
        "env": env,
        "depth": int(depth),
        "channels": None if channels is None else int(channels),
        "episodes": int(episodes),
        "seed": int(seed),
        "batch_size": None if batch_size is None else int(batch_size),
        "gamma": None if gamma is None else float(gamma),
        "final_beta": None if final_beta is None else float(final_beta),
        "baseline": None if baseline is None else bool(baseline),
        "learning_rates": {str(k): float(v) for k, v in (learning_rates or {}).items()},
        "observation_scale": None if observation_scale is None else [float(x) for x in observation_scale],
        "standardize_returns": bool(standardize_returns),
        "amsgrad": bool(amsgrad),
        "reward": reward,
        "max_steps": None if max_steps is None else int(max_steps),
        "pqc_seed": int(pqc_seed),
        "margin": None if margin is None else float(margin),
        "hidden": [int(h) for h in hidden],
        "activation": str(activation),
        "checkpoint_every_batches": int(checkpoint_every),
        "shots": None if shots is None else int(shots),
        "noise": noise,
        "trajectories": None if trajectories is None else int(trajectories),
        "gradient": gradient,
        "fixed_lambda": bool(fixed_lambda),
        "fixed_weights": bool(fixed_weights),
        "simulator": str(simulator),
    }
    if isinstance(model, dict):
        request["pqc_model"] = model
    elif isinstance(model, (str, os.PathLike)) and (str(model) in ("softmax", "raw", "dnn") or str(model) in _pqrl.preset_names()):
        request["model"] = str(model)
    elif isinstance(model, (str, os.PathLike)) and os.path.exists(model):
        with open(model, encoding="utf-8") as f:
            request["pqc_model"] = json.load(f)
    else:
        raise ValueError(f"run_spec: model '{model}' is neither softmax, raw, dnn, a preset nor a model file")
    return RunSpec(json.loads(_pqrl.paper_run_spec_json(json.dumps(request))))


def train(
    env_id: str | RunSpec,
    model: str | os.PathLike | dict[str, Any] = "softmax",
    episodes: int = 1000,
    seed: int = 0,
    *,
    threads: int = 1,
    checkpoint: str | os.PathLike | None = None,
    checkpoint_every: int = 10,
    callback: Callable[[dict[str, Any]], Any] | None = None,
    env_options: dict[str, Any] | None = None,
    qubits: int | None = None,
    **overrides: Any,
) -> dict[str, Any]:
    """REINFORCE on a run specification: `pqrl train`'s run, the same numbers for the same seed.

    ``env_id`` is an environment id, with `model`, `episodes`, `seed` and the keyword
    overrides of :func:`run_spec` (depth, batch_size, gamma, final_beta, baseline,
    learning_rates, observation_scale, standardize_returns, channels, reward, ...), or a
    :class:`RunSpec` (then those are not given). ``env_options`` takes make()'s names
    (mountain_car_reward, max_steps, pqc_seed, margin, num_channels); ``qubits`` is
    CognitiveRadio's channels. ``threads`` does not change the results.

    ``checkpoint`` (a path) is written as `pqrl train` writes DIR/checkpoint.json (so
    ``pqrl train --resume DIR`` continues a Python run and this continues a CLI one): every
    ``checkpoint_every`` batches, at the end and when the run stops early; if the file
    exists, training resumes from it (ValueError if it holds another run). After each batch
    ``callback(report)`` gets {episodes_done, episodes_total, mean_last_10, wall_seconds};
    returning False stops. Ctrl-C raises KeyboardInterrupt after the current batch, with the
    checkpoint written.

    Returns {"curve": {episode, return, length, mean_last_10, beta, wall_seconds arrays},
    "parameters": final flat parameters, "parameters_by_group": the CLI's params.json,
    "beta": final beta, "config": the trainer configuration, "spec": the RunSpec,
    "finished": whether all episodes ran}.
    """
    if isinstance(env_id, RunSpec):
        if overrides or env_options or qubits is not None:
            raise TypeError("train: a RunSpec fixes every setting; give no overrides with it")
        spec = env_id
    else:
        for name, value in (env_options or {}).items():
            if name not in _ENV_OPTION_NAMES:
                raise TypeError(f"train: unknown env option '{name}' (known: {', '.join(_ENV_OPTION_NAMES)})")
            overrides.setdefault(_ENV_OPTION_NAMES[name], value)
        if qubits is not None:
            overrides.setdefault("channels", qubits)
        spec = run_spec(env_id, model, episodes, seed, checkpoint_every=checkpoint_every, **overrides)
    trainer = _pqrl.CoreTrainer(json.dumps(spec.to_dict()), int(threads))
    if checkpoint is not None and os.path.exists(checkpoint):
        stored = RunSpec.from_checkpoint(checkpoint)
        if stored != spec:
            raise ValueError(f"train: checkpoint '{checkpoint}' holds another run ({stored}, not {spec})")
        with open(checkpoint, encoding="utf-8") as f:
            trainer.restore(f.read())
    finished = trainer.run("" if checkpoint is None else os.fspath(checkpoint), callback)
    return {
        "curve": trainer.curve(),
        "parameters": trainer.parameters,
        "parameters_by_group": json.loads(trainer.parameters_json()),
        "beta": trainer.beta,
        "config": spec.trainer,
        "spec": spec,
        "finished": finished,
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
