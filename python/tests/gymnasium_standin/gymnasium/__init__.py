"""TEST-ONLY STAND-IN for Gymnasium (see ../README.md): only the surface pqrl calls, so that
pqrl's Gymnasium code paths run in CI where the real package cannot be installed. This is
not Gymnasium; never put it on sys.path outside python/tests."""

from __future__ import annotations

import copy
import dataclasses
import importlib

import numpy as np

from . import spaces

__version__ = "0.0.0+pqrl-test-standin"
PQRL_TEST_STANDIN = True

__all__ = ["Env", "EnvSpec", "make", "register", "registry", "spaces"]


class _Seeding:
    """The seeding part Env and vector.VectorEnv share: reset(seed=...) reseeds np_random,
    which is otherwise created on first use."""

    _np_random = None
    _np_random_seed = None

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random = np.random.default_rng(seed)
            self._np_random_seed = seed

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng()
            self._np_random_seed = -1
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value
        self._np_random_seed = -1


class Env(_Seeding):
    """gymnasium.Env's seeding part: reset(seed=...) reseeds np_random (Gymnasium's
    ``super().reset(seed=seed)`` idiom); np_random is created on first use otherwise."""

    metadata = {"render_modes": []}
    render_mode = None
    spec = None

    @property
    def unwrapped(self):
        return self

    def close(self):
        pass


@dataclasses.dataclass
class EnvSpec:
    """gymnasium.envs.registration.EnvSpec's fields that make() uses."""

    id: str
    entry_point: object = None
    reward_threshold: float | None = None
    nondeterministic: bool = False
    max_episode_steps: int | None = None
    order_enforce: bool = True
    disable_env_checker: bool = False
    kwargs: dict = dataclasses.field(default_factory=dict)

    def make(self, **kwargs):
        return make(self, **kwargs)


registry: dict[str, EnvSpec] = {}


def register(id, entry_point=None, reward_threshold=None, nondeterministic=False, max_episode_steps=None,
             order_enforce=True, disable_env_checker=False, **kwargs):
    """Adds `id` to the registry (Gymnasium warns and overrides on a repeated id)."""
    registry[id] = EnvSpec(id, entry_point, reward_threshold, nondeterministic, max_episode_steps, order_enforce,
                           disable_env_checker, dict(kwargs))


def _load(entry_point):
    module, name = entry_point.split(":")
    return getattr(importlib.import_module(module), name)


def make(id, **kwargs):
    """The environment of a registered id (or an EnvSpec) with its kwargs merged over the
    registered ones; its spec set as Gymnasium's make sets it. No wrappers are applied."""
    spec = id if isinstance(id, EnvSpec) else registry[id]
    merged = copy.deepcopy(spec.kwargs)
    merged.update(kwargs)
    creator = spec.entry_point if callable(spec.entry_point) else _load(spec.entry_point)
    env = creator(**merged)
    if not isinstance(env, Env):
        raise TypeError(f"stand-in make: {type(env).__name__} is not an Env")
    env.unwrapped.spec = EnvSpec(spec.id, spec.entry_point, spec.reward_threshold, spec.nondeterministic, None,
                                 False, True, merged)
    return env
