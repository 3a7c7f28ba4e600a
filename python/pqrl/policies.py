"""PQC policies (SOFTMAX-PQC, RAW-PQC) from a preset or a model file."""

from __future__ import annotations

import json
import os

import numpy as np

from . import _pqrl

__all__ = ["PqcPolicy", "Rng", "preset_names", "preset_info", "preset_model"]

Rng = _pqrl.Rng
preset_names = _pqrl.preset_names
preset_info = _pqrl.preset_info


def preset_model(name, depth=0, qubits=0):
    """The preset model `name` as a dict (the JSON format of ``pqrl pqc preset``)."""
    return json.loads(_pqrl.preset_model_json(name, depth, qubits))


class PqcPolicy:
    """A SOFTMAX-PQC or RAW-PQC policy (Jerbi et al. 2021) on pqrl's simulator.

    ``PqcPolicy("cartpole-softmax", depth=5)`` builds a preset; ``PqcPolicy(model="m.json")``
    or ``PqcPolicy(model=dict)`` a model file. Parameters default to the seeded
    initialisation of ``pqrl pqc eval --init-seed`` (``init_seed``, default 0), or are given
    flat (``parameters=``). Groups "phi", "theta", "lambda", "w" are the layouts of
    ``pqrl pqc eval``; :meth:`get_params` / :meth:`set_params` read and write them as arrays.
    ``simulator="fused"`` runs circuits of 8 qubits and more as the Euler pass (faster; equal
    to the default "op-by-op" to rounding, not bit for bit; `pqrl train --simulator`).
    """

    def __init__(self, preset=None, *, depth=0, qubits=0, model=None, parameters=None, init_seed=0, beta=None,
                 simulator="op-by-op"):
        if (preset is None) == (model is None):
            raise ValueError("PqcPolicy: give exactly one of a preset name or model=")
        if preset is not None:
            model_json = _pqrl.preset_model_json(preset, depth, qubits)
        else:
            if depth or qubits:
                raise ValueError("PqcPolicy: depth and qubits apply to presets, not to model=")
            if isinstance(model, (str, os.PathLike)):
                with open(model, encoding="utf-8") as f:
                    model_json = f.read()
            else:
                model_json = json.dumps(model)
        if beta is not None:
            m = json.loads(model_json)
            m["beta"] = float(beta)
            model_json = json.dumps(m)
        p = None if parameters is None else np.ascontiguousarray(parameters, dtype=np.float64)
        self._core = _pqrl.CorePqcPolicy(model_json, p, int(init_seed))
        self._core.simulator = str(simulator)
        self._groups = {name: (offset, size) for name, offset, size in self._core._groups}
        # Bound C++ methods: no Python frame between the caller and the simulator.
        self.probabilities = self._core.probabilities
        self.expectations = self._core.expectations
        self.probabilities_batch = self._core.probabilities_batch
        self.grad_log_prob_batch = self._core.grad_log_prob_batch

    @property
    def model(self):
        """The model as a dict (the JSON format of ``pqrl pqc preset``)."""
        return json.loads(self._core.model_json)

    @property
    def num_actions(self):
        return self._core.num_actions

    @property
    def input_dim(self):
        return self._core.input_dim

    @property
    def num_parameters(self):
        return self._core.num_parameters

    @property
    def groups(self):
        """{name: (offset, size)} of the flat parameter vector (size-0 groups left out)."""
        return dict(self._groups)

    @property
    def parameters(self):
        """A copy of the flat parameter vector."""
        return self._core.parameters

    @parameters.setter
    def parameters(self, value):
        self._core.parameters = np.ascontiguousarray(value, dtype=np.float64)

    @property
    def simulator(self):
        """"op-by-op" (the default: the same bits everywhere) or "fused" (the Euler pass)."""
        return self._core.simulator

    @simulator.setter
    def simulator(self, value):
        self._core.simulator = str(value)

    @property
    def beta(self):
        return self._core.beta

    @beta.setter
    def beta(self, value):
        self._core.beta = float(value)

    def get_params(self, group):
        """A copy of one parameter group ("phi", "theta", "lambda", "w") as an array."""
        offset, size = self._group(group)
        return self._core.parameters[offset : offset + size].copy()

    def set_params(self, group, values):
        """Replaces one parameter group; raises ValueError on a length mismatch."""
        offset, size = self._group(group)
        values = np.asarray(values, dtype=np.float64).reshape(-1)
        if values.size != size:
            raise ValueError(f"set_params: group '{group}' has {size} parameters, got {values.size}")
        flat = self._core.parameters
        flat[offset : offset + size] = values
        self._core.parameters = flat

    def split(self, flat):
        """A flat vector (parameters or gradient) as {group: array}."""
        flat = np.asarray(flat)
        return {name: flat[..., o : o + s].copy() for name, (o, s) in self._groups.items()}

    def _group(self, group):
        try:
            return self._groups[group]
        except KeyError:
            raise KeyError(f"PqcPolicy: no parameter group '{group}' (groups: {', '.join(self._groups)})") from None

    def grad_log_prob(self, obs, action):
        """∇ log π(action|obs) with respect to the flat parameters (an array)."""
        return self._core._grad_log_prob(obs, int(action))[1]

    def log_prob_and_grad(self, obs, action):
        """(log π(action|obs), ∇ log π(action|obs))."""
        return self._core._grad_log_prob(obs, int(action))

    def sample(self, obs, rng_or_seed):
        """An action drawn from π(·|obs): with a :class:`pqrl.Rng` (or an int seed, a fresh
        Rng(seed)) exactly as the C++ library draws; with a numpy Generator by inverse CDF."""
        if isinstance(rng_or_seed, np.random.Generator):
            p = self._core.probabilities(obs)
            u = rng_or_seed.random()
            return int(min(np.searchsorted(np.cumsum(p), u, side="right"), p.size - 1))
        rng = rng_or_seed if isinstance(rng_or_seed, _pqrl.Rng) else _pqrl.Rng(int(rng_or_seed))
        return self._core._sample(obs, rng)

    def __reduce__(self):
        return (
            _rebuild_policy,
            (self._core.model_json, self._core.parameters, self._core.beta, self._core.simulator),
        )

    def __repr__(self):
        m = self.model
        return f"PqcPolicy({m['kind']}, qubits={m['qubits']}, depth={m['depth']}, parameters={self.num_parameters})"


def _rebuild_policy(model_json, parameters, beta, simulator="op-by-op"):
    policy = PqcPolicy(model=json.loads(model_json), parameters=parameters, simulator=simulator)
    if policy._core.is_softmax:
        policy.beta = beta
    return policy
