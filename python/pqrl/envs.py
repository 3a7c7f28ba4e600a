"""Environments with Gymnasium's API over pqrl's C++ environments.

Every environment id of the C++ registry (CartPole-v1, MountainCar-v0, Acrobot-v1,
CognitiveRadio, SL-PQC, Cliffwalk-PQC) and the three DLP environments (SL-DLP-v0,
Cliffwalk-DLP-v0, Deterministic-DLP-v0) has a class here; :func:`make` builds one by id.

Gymnasium's contract: ``reset(*, seed=None, options=None) -> (obs, info)``;
``step(action) -> (obs, reward, terminated, truncated, info)``; stepping before a reset or
after the episode ended raises RuntimeError. ``reset(seed=None)`` continues the
environment's own stream once it has been seeded; the first reset without a seed seeds
it from the operating system's entropy, as Gymnasium does (pass a seed to reproduce).
Each environment carries its standard time limit inside (C++'s TimeLimit), so
``truncated`` comes from the environment itself.
"""

from __future__ import annotations

import dataclasses
import secrets

import numpy as np

from . import _pqrl
from . import spaces as _spaces

if _spaces.HAVE_GYMNASIUM:  # pragma: no cover - depends on the machine
    import gymnasium as _gym

    _EnvBases = (_gym.Env,)
else:
    _gym = None
    _EnvBases = ()

__all__ = [
    "EnvSpec",
    "make",
    "registry",
    "CartPoleEnv",
    "MountainCarEnv",
    "AcrobotEnv",
    "CognitiveRadioEnv",
    "SlPqcEnv",
    "CliffwalkPqcEnv",
    "SlDlpEnv",
    "CliffwalkDlpEnv",
    "DeterministicDlpEnv",
]

_UINT64 = 1 << 64


def _check_seed(seed):
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"reset: seed must be an int or None, got {type(seed).__name__}")
    seed = int(seed)
    if not 0 <= seed < _UINT64:
        raise ValueError(f"reset: seed {seed} outside [0, 2**64)")
    return seed


@dataclasses.dataclass(frozen=True)
class EnvSpec:
    """What :func:`make` needs to rebuild an environment (Gymnasium's EnvSpec fields)."""

    id: str
    entry_point: str
    max_episode_steps: int | None
    kwargs: dict = dataclasses.field(default_factory=dict)
    reward_threshold: float | None = None
    nondeterministic: bool = False

    def make(self):
        """A new environment of this spec."""
        return make(self.id, **self.kwargs)


class _GymnasiumParts:
    """Gymnasium's attributes shared by every environment class here."""

    metadata = {"render_modes": [], "render_fps": None}
    render_mode = None

    @property
    def unwrapped(self):
        """The environment itself (its time limit is part of the C++ object)."""
        return self

    def render(self):
        """No rendering (render_mode is None)."""
        return None

    def close(self):
        """Nothing to release; may be called any number of times."""
        self._closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _seed_gymnasium(self, seed):
        if _gym is not None:  # pragma: no cover - keeps gymnasium.Env's np_random in step
            _gym.Env.reset(self, seed=seed)

    def _episode_seed(self, seed):
        """The seed reset() passes on: the one given, a fresh random one for the first
        unseeded reset, or None (continue the generator) afterwards."""
        seed = _check_seed(seed)
        if seed is None and not self._seeded:
            seed = secrets.randbits(64)
        if seed is not None:
            self._seeded = True
            self._seed_gymnasium(seed)
        return seed

    def __str__(self):
        return f"<{type(self).__name__}<{self.spec.id}>>"


def _make_classic_class(name, env_id, doc):
    def __init__(self, render_mode=None, **options):
        if render_mode is not None:
            raise ValueError(f"{env_id}: render_mode {render_mode!r} (only None is supported)")
        _pqrl.CoreEnv.__init__(self, env_id, dict(options))
        self._seeded = False
        self._closed = False
        self.action_space = _spaces.Discrete(self._num_actions)
        self.observation_space = _spaces.Box(self._low, self._high, dtype=np.float64)
        limit = options.get("max_steps") or _pqrl.standard_time_limit(env_id)
        self.spec = EnvSpec(env_id, f"pqrl:{name}", limit, dict(options))

    def reset(self, *, seed=None, options=None):
        """Starts an episode; returns (observation, info). See the module docstring for seeds."""
        seed = self._episode_seed(seed)
        return self._reset(seed), {}

    def _get(self):
        return self._get_state()

    def _set(self, value):
        self._set_state(np.asarray(value, dtype=np.float64))

    def __reduce__(self):
        return (_rebuild, (env_id, self.spec.kwargs, self._journal(), self._seeded))

    def __deepcopy__(self, memo):
        return _rebuild(env_id, self.spec.kwargs, self._journal(), self._seeded)

    namespace = {
        "__doc__": doc,
        "__init__": __init__,
        "reset": reset,
        "state": property(
            _get,
            _set,
            doc="The physical state (float64 array) the observation is computed from; setting it "
            "starts an episode in that state (the time limit counts from 0).",
        ),
        "__reduce__": __reduce__,
        "__deepcopy__": __deepcopy__,
        "__copy__": lambda self: self.__deepcopy__({}),
    }
    return type(name, (_GymnasiumParts, _pqrl.CoreEnv) + _EnvBases, namespace)


CartPoleEnv = _make_classic_class(
    "CartPoleEnv",
    "CartPole-v1",
    "CartPole-v1, bit-identical to Gymnasium's (observations float32-rounded, held as float64); "
    "time limit 500. Options: max_steps.",
)
MountainCarEnv = _make_classic_class(
    "MountainCarEnv",
    "MountainCar-v0",
    "MountainCar-v0, bit-identical to Gymnasium's; time limit 200. Options: max_steps, "
    "mountain_car_reward ('standard': -1 per step, 'height': the paper's -1 + height).",
)
AcrobotEnv = _make_classic_class(
    "AcrobotEnv", "Acrobot-v1", "Acrobot-v1, bit-identical to Gymnasium's; time limit 500. Options: max_steps."
)
CognitiveRadioEnv = _make_classic_class(
    "CognitiveRadioEnv",
    "CognitiveRadio",
    "CognitiveRadio (Chen et al.); time limit 100. Options: num_channels (2...5), "
    "max_collisions (0: never), max_steps.",
)
SlPqcEnv = _make_classic_class(
    "SlPqcEnv",
    "SL-PQC",
    "SL-PQC: states labelled by a generating PQC; time limit 20. Options: margin, pqc_seed, max_steps.",
)
CliffwalkPqcEnv = _make_classic_class(
    "CliffwalkPqcEnv",
    "Cliffwalk-PQC",
    "Cliffwalk-PQC: a cliff walk labelled by a generating PQC; time limit 20. Options: margin, "
    "pqc_seed, path_length, max_steps.",
)


def _rebuild(env_id, kwargs, journal, seeded):
    env = make(env_id, **kwargs)
    env._replay(journal)
    env._seeded = seeded
    return env


# --- DLP environments ---------------------------------------------------------------


def _dlp_instance(bits, prime, smooth, instance_seed):
    """(p, g, s) drawn from instance_seed: p from derive_seed(seed, 0), a random generator g
    from derive_seed(seed, 1), s uniform in [0, p-2] from derive_seed(seed, 2)."""
    if prime not in ("safe", "smooth"):
        raise ValueError(f"DLP environment: prime {prime!r} (one of 'safe', 'smooth')")
    p, _ = _pqrl.prime(
        int(bits),
        prime == "safe",
        int(smooth) if prime == "smooth" else None,
        _pqrl.derive_seed(instance_seed, 0),
    )
    g = _pqrl.generator(p, _pqrl.derive_seed(instance_seed, 1))
    s = _pqrl.random_below(p - 1, _pqrl.derive_seed(instance_seed, 2))
    return p, g, s


class _DlpEnv(_GymnasiumParts, *_EnvBases):
    """Common part of the DLP environments: an instance (p, g, s) and Gymnasium's API.

    The instance is either given (``p``, ``g``, ``s``) or drawn from ``instance_seed`` at
    ``bits`` bits (``prime='safe'`` or ``'smooth'`` with p-1 ``smooth``-smooth). Actions are
    Discrete(2): 0 is label +1, 1 is label -1. An observation is a dict: ``x`` (a Python int
    of any size, 0 for Deterministic-DLP's limbo), ``bits`` (x's bits as float64, most
    significant first, ``p.bit_length()`` of them) and ``label`` (+1/-1 where the environment
    shows it, else 0). The discrete logs the environment drew are not reachable from here.
    """

    _kind = ""
    _config_keys = ()

    def __init__(
        self,
        render_mode=None,
        *,
        p=None,
        g=None,
        s=None,
        bits=16,
        prime="safe",
        smooth=1 << 8,
        instance_seed=0,
        **config,
    ):
        if render_mode is not None:
            raise ValueError(f"{self._kind}: render_mode {render_mode!r} (only None is supported)")
        unknown = set(config) - set(self._config_keys)
        if unknown:
            raise TypeError(f"{self._kind}: unknown option(s) {sorted(unknown)} (known: {list(self._config_keys)})")
        if p is None:
            if g is not None or s is not None:
                raise ValueError(f"{self._kind}: g and s need p")
            p, g, s = _dlp_instance(bits, prime, smooth, int(instance_seed))
        else:
            p = int(p)
            g = _pqrl.generator(p, None) if g is None else int(g)
            s = _pqrl.random_below(p - 1, _pqrl.derive_seed(int(instance_seed), 2)) if s is None else int(s)
        self._core = _pqrl.CoreDlpEnv(self._kind, p, g, s, dict(config))
        self._seeded = False
        self._closed = False
        self.action_space = _spaces.Discrete(2)
        n = self._core._bits
        self.observation_space = _spaces.Dict(
            {
                "x": _spaces.IntegerRange(0, p - 1),
                "bits": _spaces.Box(0.0, 1.0, shape=(n,), dtype=np.float64),
                "label": _spaces.Discrete(3, start=-1),
            }
        )
        kwargs = dict(config, p=p, g=g, s=s)
        self.spec = EnvSpec(self._kind + "-v0", f"pqrl:{type(self).__name__}", config.get("horizon"), kwargs)

    @property
    def p(self):
        """The prime modulus (public)."""
        return self._core.p

    @property
    def g(self):
        """The generator of Z_p^* (public)."""
        return self._core.g

    @property
    def gamma(self):
        """The discount factor."""
        return self._core.gamma

    @staticmethod
    def _obs(t):
        return {"x": t[0], "bits": t[1], "label": t[2]}

    def reset(self, *, seed=None, options=None):
        """Starts an episode; returns (observation, info)."""
        seed = self._episode_seed(seed)
        return self._obs(self._core._reset(seed)), {}

    def step(self, action):
        """Applies the label action; returns (observation, reward, terminated, truncated, info)."""
        obs, reward, terminated, truncated, info = self._core._step(action)
        return self._obs(obs), reward, terminated, truncated, info

    def __reduce__(self):
        return (_rebuild_dlp, (type(self), self.spec.kwargs, self._core._journal(), self._seeded))

    def __deepcopy__(self, memo):
        return _rebuild_dlp(type(self), self.spec.kwargs, self._core._journal(), self._seeded)


def _rebuild_dlp(cls, kwargs, journal, seeded):
    env = cls(**kwargs)
    env._core._replay(journal)
    env._seeded = seeded
    return env


class SlDlpEnv(_DlpEnv):
    """SL-DLP (Lemma 4): i.i.d. uniform x in Z_p^*, reward +1 for the right label f_s(x) and -1
    otherwise; episodes of ``horizon`` steps (default 1) end with terminated. Options:
    horizon, gamma."""

    _kind = "SL-DLP"
    _config_keys = ("horizon", "gamma")


class CliffwalkDlpEnv(_DlpEnv):
    """Cliffwalk-DLP (Lemma 5): the states 1...p-1 in a circle; the right action moves on (or
    slips with probability ``delta``), a wrong one ends the episode with -1. Options: delta
    (0.86), gamma (0.9), horizon (None: none), max_group_operations_per_log."""

    _kind = "Cliffwalk-DLP"
    _config_keys = ("delta", "gamma", "horizon", "max_group_operations_per_log")


class DeterministicDlpEnv(_DlpEnv):
    """Deterministic-DLP (Lemma 6): k labelled training states, then a test state; reset(seed)
    draws the instance of that seed, reset() continues it. Episodes of k+1 steps end with
    truncated. Options: k (64)."""

    _kind = "Deterministic-DLP"
    _config_keys = ("k",)


# --- the registry -------------------------------------------------------------------

registry = {
    "CartPole-v1": CartPoleEnv,
    "MountainCar-v0": MountainCarEnv,
    "Acrobot-v1": AcrobotEnv,
    "CognitiveRadio": CognitiveRadioEnv,
    "SL-PQC": SlPqcEnv,
    "Cliffwalk-PQC": CliffwalkPqcEnv,
    "SL-DLP-v0": SlDlpEnv,
    "Cliffwalk-DLP-v0": CliffwalkDlpEnv,
    "Deterministic-DLP-v0": DeterministicDlpEnv,
}
"""Every environment id and its class."""


def make(env_id, **options):
    """A new environment by id (one of ``pqrl.registry``), with its keyword options.

    Classic control and the PQC tasks take the C++ registry's options (``max_steps``,
    ``mountain_car_reward``, ``num_channels``, ``max_collisions``, ``margin``, ``pqc_seed``,
    ``path_length``); the DLP environments take an instance (``p``, ``g``, ``s``, or
    ``bits``, ``prime``, ``smooth``, ``instance_seed``) and their configuration (see their
    classes). Raises ValueError naming an unknown id, TypeError for an unknown option.

    >>> env = make("CartPole-v1")
    >>> obs, info = env.reset(seed=1)
    >>> obs, reward, terminated, truncated, info = env.step(0)
    """
    try:
        cls = registry[env_id]
    except KeyError:
        raise ValueError(f"make: unknown environment '{env_id}' (one of {', '.join(registry)})") from None
    return cls(**options)


def _register_with_gymnasium():  # pragma: no cover - depends on the machine
    """Registers every id with Gymnasium under the namespace pqrl/ (gymnasium.make('pqrl/CartPole-v1'))."""
    if _gym is None:
        return
    for env_id, cls in registry.items():
        full = "pqrl/" + env_id
        if full not in _gym.registry:
            _gym.register(id=full, entry_point=f"pqrl.envs:{cls.__name__}", disable_env_checker=True)


_register_with_gymnasium()
