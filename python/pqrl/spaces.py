"""Action and observation spaces with Gymnasium's interface.

When the ``gymnasium`` package is importable, :func:`Discrete`, :func:`Box`, :func:`Dict`,
:func:`MultiDiscrete` and :func:`Tuple` return real ``gymnasium.spaces`` objects; otherwise
the small classes below, which have the same attributes (``n``, ``start``, ``nvec``, ``low``,
``high``, ``shape``, ``dtype``, ``spaces``) and methods (``sample()``, ``contains()``,
``seed()``, ``in``). :class:`IntegerRange` (an integer of any
size in [low, high], the DLP environments' state x) has no Gymnasium counterpart; it derives
from ``gymnasium.spaces.Space`` when Gymnasium is there.
"""

from __future__ import annotations

import numpy as np

try:  # Gymnasium is optional: real gymnasium.spaces objects when it is there.
    import gymnasium as _gym
    import gymnasium.spaces as _gym_spaces
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None
    _gym_spaces = None

HAVE_GYMNASIUM = _gym is not None

__all__ = ["Discrete", "Box", "Dict", "MultiDiscrete", "Tuple", "IntegerRange", "HAVE_GYMNASIUM"]


class _Space:
    """Common part of the fallback spaces: a seeded NumPy generator for sample()."""

    def __init__(self, shape, dtype, seed=None):
        self._shape = None if shape is None else tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random = np.random.default_rng(seed)

    @property
    def shape(self):
        """The shape of an element (None where it has none)."""
        return self._shape

    @property
    def np_random(self):
        """The generator sample() draws from."""
        return self._np_random

    def seed(self, seed=None):
        """Reseeds sample()'s generator; returns [seed]."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)


class _Discrete(_Space):
    """{start, ..., start + n - 1}, as gymnasium.spaces.Discrete."""

    def __init__(self, n, seed=None, start=0):
        if int(n) < 1:
            raise ValueError(f"Discrete: n {n} (need >= 1)")
        self.n = np.int64(n)
        self.start = np.int64(start)
        super().__init__((), np.int64, seed)

    def sample(self, mask=None):
        """A uniform element (an np.int64)."""
        return np.int64(self.start + self._np_random.integers(self.n))

    def contains(self, x):
        """Whether x is an integer in the space (Python int or NumPy integer scalar/0-d array)."""
        if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
            v = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            v = int(x)
        else:
            return False
        return int(self.start) <= v < int(self.start + self.n)

    def __repr__(self):
        return f"Discrete({int(self.n)})" if self.start == 0 else f"Discrete({int(self.n)}, start={int(self.start)})"

    def __eq__(self, other):
        return isinstance(other, _Discrete) and self.n == other.n and self.start == other.start


class _Box(_Space):
    """A box [low, high] of real vectors, as gymnasium.spaces.Box."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        low = np.asarray(low, dtype=dtype)
        high = np.asarray(high, dtype=dtype)
        if shape is not None:
            low = np.broadcast_to(low, shape).copy()
            high = np.broadcast_to(high, shape).copy()
        if low.shape != high.shape:
            raise ValueError(f"Box: low shape {low.shape} != high shape {high.shape}")
        self.low = low
        self.high = high
        super().__init__(low.shape, dtype, seed)

    def is_bounded(self, manner="both"):
        """Whether the box is bounded below, above or both (as Gymnasium's)."""
        below = bool(np.all(np.isfinite(self.low)))
        above = bool(np.all(np.isfinite(self.high)))
        return {"both": below and above, "below": below, "above": above}[manner]

    def sample(self, mask=None):
        """Uniform on bounded components, exponential/normal on unbounded ones (as Gymnasium)."""
        out = np.empty(self.shape, dtype=np.float64)
        lo, hi = self.low.astype(np.float64), self.high.astype(np.float64)
        both = np.isfinite(lo) & np.isfinite(hi)
        none = ~np.isfinite(lo) & ~np.isfinite(hi)
        below = np.isfinite(lo) & ~np.isfinite(hi)
        above = ~np.isfinite(lo) & np.isfinite(hi)
        out[both] = self._np_random.uniform(lo[both], hi[both])
        out[none] = self._np_random.normal(size=int(none.sum()))
        out[below] = lo[below] + self._np_random.exponential(size=int(below.sum()))
        out[above] = hi[above] - self._np_random.exponential(size=int(above.sum()))
        return out.astype(self.dtype)

    def contains(self, x):
        """Whether x is an array of the box's shape and dtype kind within the bounds."""
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(
            x.shape == self.shape
            and np.can_cast(x.dtype, self.dtype)
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (
            isinstance(other, _Box)
            and self.shape == other.shape
            and self.dtype == other.dtype
            and np.array_equal(self.low, other.low)
            and np.array_equal(self.high, other.high)
        )


class _Dict(_Space):
    """A dictionary of named subspaces, as gymnasium.spaces.Dict."""

    def __init__(self, spaces, seed=None):
        self.spaces = dict(spaces)
        super().__init__(None, None, seed)

    def __getitem__(self, key):
        return self.spaces[key]

    def keys(self):
        return self.spaces.keys()

    def seed(self, seed=None):
        super().seed(seed)
        for i, s in enumerate(self.spaces.values()):
            s.seed(None if seed is None else seed + i)
        return [seed]

    def sample(self, mask=None):
        return {k: s.sample() for k, s in self.spaces.items()}

    def contains(self, x):
        return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(
            self.spaces[k].contains(v) for k, v in x.items()
        )

    def __repr__(self):
        return "Dict(" + ", ".join(f"{k!r}: {s}" for k, s in self.spaces.items()) + ")"


class _MultiDiscrete(_Space):
    """Integer arrays with component i in {start[i], ..., start[i] + nvec[i] - 1}, as
    gymnasium.spaces.MultiDiscrete (a vector environment's actions and DLP labels)."""

    def __init__(self, nvec, dtype=np.int64, seed=None, start=None):
        self.nvec = np.asarray(nvec, dtype=dtype)
        self.start = np.zeros_like(self.nvec) if start is None else np.asarray(start, dtype=dtype)
        if self.start.shape != self.nvec.shape:
            raise ValueError(f"MultiDiscrete: start shape {self.start.shape} != nvec shape {self.nvec.shape}")
        if np.any(self.nvec < 1):
            raise ValueError(f"MultiDiscrete: nvec {self.nvec} (need every entry >= 1)")
        super().__init__(self.nvec.shape, dtype, seed)

    def sample(self, mask=None):
        """A uniform element (an array of the space's dtype)."""
        return (self.start + self._np_random.integers(self.nvec)).astype(self.dtype)

    def contains(self, x):
        """Whether x is an integer array of the space's shape within the bounds."""
        if isinstance(x, (list, tuple)):
            x = np.asarray(x)
        return bool(
            isinstance(x, np.ndarray)
            and x.shape == self.shape
            and np.issubdtype(x.dtype, np.integer)
            and np.all(self.start <= x)
            and np.all(x < self.start + self.nvec)
        )

    def __repr__(self):
        if np.any(self.start != 0):
            return f"MultiDiscrete({self.nvec}, start={self.start})"
        return f"MultiDiscrete({self.nvec})"

    def __eq__(self, other):
        return (
            isinstance(other, _MultiDiscrete)
            and np.array_equal(self.nvec, other.nvec)
            and np.array_equal(self.start, other.start)
        )


class _Tuple(_Space):
    """A tuple of subspaces, as gymnasium.spaces.Tuple (an element is a tuple)."""

    def __init__(self, spaces, seed=None):
        self.spaces = tuple(spaces)
        super().__init__(None, None, seed)

    def __getitem__(self, index):
        return self.spaces[index]

    def __len__(self):
        return len(self.spaces)

    def seed(self, seed=None):
        super().seed(seed)
        for i, s in enumerate(self.spaces):
            s.seed(None if seed is None else seed + i)
        return [seed]

    def sample(self, mask=None):
        return tuple(s.sample() for s in self.spaces)

    def contains(self, x):
        if isinstance(x, (list, np.ndarray)):
            x = tuple(x)
        return isinstance(x, tuple) and len(x) == len(self.spaces) and all(
            s.contains(v) for s, v in zip(self.spaces, x)
        )

    def __repr__(self):
        return "Tuple(" + ", ".join(str(s) for s in self.spaces) + ")"

    def __eq__(self, other):
        return isinstance(other, _Tuple) and self.spaces == other.spaces


_SpaceBase = _gym_spaces.Space if HAVE_GYMNASIUM else _Space


class IntegerRange(_SpaceBase):
    """Integers of any size in [low, high] (Python ints); the DLP environments' x."""

    def __init__(self, low, high, seed=None):
        self.low = int(low)
        self.high = int(high)
        if HAVE_GYMNASIUM:
            super().__init__(shape=None, dtype=None, seed=seed)
        else:
            super().__init__(None, None, seed)

    def sample(self, mask=None):
        """A uniform integer in [low, high] (any size), from the space's generator."""
        span = self.high - self.low + 1
        nbytes = (span.bit_length() + 7) // 8 + 8  # 64 extra bits: bias below 2^-64
        r = int.from_bytes(self.np_random.bytes(nbytes), "little")
        return self.low + r % span

    def contains(self, x):
        return isinstance(x, (int, np.integer)) and not isinstance(x, bool) and self.low <= int(x) <= self.high

    @property
    def is_np_flattenable(self):
        return False

    def __repr__(self):
        return f"IntegerRange({self.low}, {self.high})"

    def __eq__(self, other):
        return isinstance(other, IntegerRange) and (self.low, self.high) == (other.low, other.high)


def Discrete(n, start=0, seed=None):
    """The integers {start, ..., start + n - 1}."""
    if HAVE_GYMNASIUM:
        return _gym_spaces.Discrete(int(n), seed=seed, start=int(start))
    return _Discrete(n, seed=seed, start=start)


def Box(low, high, shape=None, dtype=np.float64, seed=None):
    """Real arrays with componentwise bounds [low, high] (±inf where unbounded)."""
    if HAVE_GYMNASIUM:
        return _gym_spaces.Box(low, high, shape=shape, dtype=dtype, seed=seed)
    return _Box(low, high, shape=shape, dtype=dtype, seed=seed)


def Dict(spaces, seed=None):
    """Named subspaces (an observation is a dict with the same keys)."""
    if HAVE_GYMNASIUM:
        return _gym_spaces.Dict(spaces, seed=seed)
    return _Dict(spaces, seed=seed)


def MultiDiscrete(nvec, start=None, seed=None):
    """Integer arrays, component i in {start[i], ..., start[i] + nvec[i] - 1} (start 0 if None)."""
    if HAVE_GYMNASIUM:
        return _gym_spaces.MultiDiscrete(nvec, seed=seed, start=start)
    return _MultiDiscrete(nvec, seed=seed, start=start)


def Tuple(spaces, seed=None):
    """A tuple of subspaces (an element is a tuple)."""
    if HAVE_GYMNASIUM:
        return _gym_spaces.Tuple(spaces, seed=seed)
    return _Tuple(spaces, seed=seed)
