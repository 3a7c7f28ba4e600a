"""Vectorised environments: N copies of one environment stepped in one C++ call."""

from __future__ import annotations

import secrets

from typing import Any

import numpy as np
import numpy.typing as npt

from . import _pqrl
from . import spaces as _spaces
from .envs import _check_seed, _DlpEnv, make, registry

__all__ = ["VectorEnv", "make_vec"]

if _spaces.HAVE_GYMNASIUM:
    import gymnasium.vector as _gym_vector

    _VectorBases = (_gym_vector.VectorEnv,)
    # Gymnasium's vector wrappers require the enum (1.1 and later), not its string value.
    _NEXT_STEP = getattr(getattr(_gym_vector, "AutoresetMode", None), "NEXT_STEP", "NextStep")
else:
    _gym_vector = None
    _VectorBases = ()
    _NEXT_STEP = "NextStep"


class VectorEnv(*_VectorBases):
    """N copies of one environment (any id of ``pqrl.registry``), Gymnasium's vector API.

    ``reset(seed=S)`` seeds copy i with S + i (Gymnasium's convention; a list gives one seed
    per copy) and returns (observations, info); ``step(actions)`` takes N actions (a 1-D integer array) and returns
    (observations, rewards (N,), terminated (N,), truncated (N,), info), all NumPy arrays.
    Autoreset is Gymnasium's next-step mode (``metadata['autoreset_mode']``): the step after a
    copy's episode ended resets that copy, ignores its action and reports reward 0,
    terminated = truncated = False with the first observation of the new episode. The GIL is
    released while the copies step; an action outside the action space raises IndexError and
    moves no copy.

    Observations are what Gymnasium's own vectorisation (``gymnasium.vector.SyncVectorEnv``)
    makes of the single environment's: an (N, d) float64 array for the real-vector
    environments; for the DLP environments a dict ``{"x": tuple of N Python ints, "bits": (N,
    bit_length(p)) float64 array, "label": (N,) int64 array}``. ``x`` stays a tuple of Python
    ints because x is an integer of any size (the single environment's ``IntegerRange``
    space, which Gymnasium batches as a ``Tuple``). ``observation_space`` is that batched
    space, ``single_observation_space`` the single one; ``action_space`` is
    ``MultiDiscrete([n] * N)``. When ``gymnasium`` is importable the class derives from
    ``gymnasium.vector.VectorEnv`` and ``metadata['autoreset_mode']`` is
    ``gymnasium.vector.AutoresetMode.NEXT_STEP`` (whose value is ``"NextStep"``).

    A vector environment pickles: the copy continues bit for bit (each copy's journal since
    its last seeded reset is replayed, so it grows with the steps taken since then).
    """

    metadata = {"autoreset_mode": _NEXT_STEP, "render_modes": []}
    render_mode = None

    def __init__(self, env_id: str, num_envs: int, **options: Any) -> None:
        if env_id not in registry:
            raise ValueError(f"make_vec: unknown environment '{env_id}' (one of {', '.join(registry)})")
        n = int(num_envs)
        if n < 1:
            raise ValueError(f"make_vec: num_envs {num_envs} (need >= 1)")
        self.env_id = env_id
        self.num_envs = n
        self._seeded = False
        self.closed = False
        single = make(env_id, **options)  # checks the options; gives the spaces (and a DLP instance)
        self._options = dict(single.spec.kwargs) if isinstance(single, _DlpEnv) else dict(options)
        self.single_observation_space = single.observation_space
        self.single_action_space = single.action_space
        self.action_space = _spaces.MultiDiscrete(np.full(n, int(single.action_space.n)))
        self._dlp = isinstance(single, _DlpEnv)
        if self._dlp:
            core = single._core
            self._core = _pqrl.CoreDlpVecEnv(core._kind, core.p, core.g, core._s, dict(core._config), n)
            bits = core._bits
            x_space = single.observation_space["x"]
            self.observation_space = _spaces.Dict(
                {
                    "x": _spaces.Tuple([_spaces.IntegerRange(x_space.low, x_space.high) for _ in range(n)]),
                    "bits": _spaces.Box(0.0, 1.0, shape=(n, bits), dtype=np.float64),
                    "label": _spaces.MultiDiscrete(np.full(n, 3), start=np.full(n, -1)),
                }
            )
        else:
            self._core = _pqrl.CoreVecEnv(env_id, dict(options), n)
            low, high = self._core._low, self._core._high
            self.observation_space = _spaces.Box(np.tile(low, (n, 1)), np.tile(high, (n, 1)), dtype=np.float64)

    @property
    def unwrapped(self):
        """The vector environment itself."""
        return self

    def _obs(self, raw):
        if self._dlp:
            return {"x": raw[0], "bits": raw[1], "label": raw[2]}
        return raw

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Any, dict[str, Any]]:
        """Resets every copy; returns (observations, info). As Gymnasium's vector environments:
        an int S seeds copy i with S + i, a list gives each copy its seed (None: that copy
        continues its stream), None lets every copy continue its own stream (the first reset
        then takes a seed from the operating system)."""
        n = self.num_envs
        if isinstance(seed, (list, tuple)):
            if len(seed) != n:
                raise ValueError(f"reset: {len(seed)} seeds for {n} copies")
            seeds = [_check_seed(s) for s in seed]
            if not self._seeded:  # as the first reset without seed: seeds from the operating system
                seeds = [secrets.randbits(63) if s is None else s for s in seeds]
            first = next((s for s in seeds if s is not None), None)
        else:
            first = _check_seed(seed)
            if first is None and not self._seeded:
                first = secrets.randbits(63)
            if first is not None and first + n > 1 << 64:
                raise ValueError(f"reset: seed {first} + {n} copies exceeds 2**64")
            seeds = [None] * n if first is None else [first + i for i in range(n)]
        if any(s is not None for s in seeds):
            self._seeded = True
            if _gym_vector is not None:  # seeds gymnasium.vector.VectorEnv's np_random
                _gym_vector.VectorEnv.reset(self, seed=first)
        return self._obs(self._core._reset(seeds)), {}

    def step(self, actions: npt.ArrayLike) -> tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Steps every copy; see the class docstring."""
        if self._dlp:
            obs, rewards, terminated, truncated, info = self._core._step(actions)
            return self._obs(obs), rewards, terminated, truncated, info
        return self._core.step(actions)

    def render(self):
        """No rendering (render_mode is None)."""
        return None

    def close(self, **kwargs):
        """Nothing to release; may be called any number of times."""
        self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __reduce__(self):
        return (_rebuild_vec, (self.env_id, self.num_envs, self._options, self._core._journal(), self._seeded))

    def __deepcopy__(self, memo):
        return _rebuild_vec(self.env_id, self.num_envs, self._options, self._core._journal(), self._seeded)

    def __repr__(self):
        return f"VectorEnv({self.env_id}, num_envs={self.num_envs})"


def _rebuild_vec(env_id, num_envs, options, journals, seeded):
    env = VectorEnv(env_id, num_envs, **options)
    env._core._replay(journals)
    env._seeded = seeded
    return env


def make_vec(env_id: str, num_envs: int, seed: int | None = None, **options: Any) -> VectorEnv:
    """N copies of ``env_id`` stepped in one C++ call (see :class:`VectorEnv`), with the
    options of :func:`pqrl.make`; with ``seed``, the copies are reset with seeds seed,
    seed + 1, ... before the first step. The DLP environments' copies share one instance
    (p, g, s), drawn once from the options as :func:`pqrl.make` draws it.

    >>> vec = make_vec("CartPole-v1", 8, seed=0)
    >>> obs, rewards, terminated, truncated, info = vec.step(vec.action_space.sample())
    """
    env = VectorEnv(env_id, num_envs, **options)
    if seed is not None:
        env.reset(seed=seed)
    return env
