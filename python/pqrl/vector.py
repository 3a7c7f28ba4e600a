"""Vectorised environments: N copies of one environment stepped in one C++ call."""

from __future__ import annotations

import numpy as np

from . import _pqrl
from . import spaces as _spaces
from .envs import _check_seed, registry

__all__ = ["VectorEnv", "make_vec"]


class VectorEnv:
    """N copies of a classic-control or PQC environment, Gymnasium's vector API.

    ``reset(seed=S)`` seeds copy i with S + i (Gymnasium's convention) and returns
    (observations (N, d), info); ``step(actions)`` takes N actions and returns
    (observations (N, d), rewards (N,), terminated (N,), truncated (N,), info), all NumPy
    arrays. Autoreset is Gymnasium's next-step mode (``metadata['autoreset_mode']``): the
    step after a copy's episode ended resets that copy, ignores its action and reports
    reward 0, terminated = truncated = False with the first observation of the new episode.
    The GIL is released while the copies step.
    """

    metadata = {"autoreset_mode": "NextStep", "render_modes": []}
    render_mode = None

    def __init__(self, env_id, num_envs, **options):
        if env_id not in registry:
            raise ValueError(f"make_vec: unknown environment '{env_id}' (one of {', '.join(registry)})")
        if env_id.endswith("-DLP-v0"):
            raise ValueError(f"make_vec: {env_id} observes integers of any size; use a list of pqrl.make() copies")
        self._core = _pqrl.CoreVecEnv(env_id, dict(options), int(num_envs))
        self.env_id = env_id
        self.num_envs = int(num_envs)
        self._options = dict(options)
        self._seeded = False
        self.single_action_space = _spaces.Discrete(self._core._num_actions)
        self.single_observation_space = _spaces.Box(self._core._low, self._core._high, dtype=np.float64)
        n = self.num_envs
        self.observation_space = _spaces.Box(
            np.tile(self._core._low, (n, 1)), np.tile(self._core._high, (n, 1)), dtype=np.float64
        )
        if _spaces.HAVE_GYMNASIUM:  # pragma: no cover
            import gymnasium.spaces as gs

            self.action_space = gs.MultiDiscrete(np.full(n, self._core._num_actions))
        else:
            self.action_space = None  # no MultiDiscrete fallback; use single_action_space

    def reset(self, *, seed=None, options=None):
        """Resets every copy; returns (observations, info)."""
        seed = _check_seed(seed)
        if seed is None and not self._seeded:
            import secrets

            seed = secrets.randbits(63)
        if seed is not None:
            self._seeded = True
        return self._core._reset(seed), {}

    def step(self, actions):
        """Steps every copy; see the class docstring."""
        return self._core.step(actions)

    def close(self):
        """Nothing to release; may be called any number of times."""

    def __getstate__(self):
        raise TypeError("VectorEnv does not pickle; pickle the single environments (pqrl.make) instead")


def make_vec(env_id, num_envs, seed=None, **options):
    """N copies of ``env_id`` stepped in one C++ call (see :class:`VectorEnv`); with ``seed``,
    the copies are reset with seeds seed, seed + 1, ... before the first step."""
    env = VectorEnv(env_id, num_envs, **options)
    if seed is not None:
        env.reset(seed=seed)
    return env
