"""TEST-ONLY STAND-IN for gymnasium.spaces (see ../README.md): Space, Discrete, Box, Dict,
MultiDiscrete, Tuple with Gymnasium 1.x's constructor signatures, attributes and
contains()/sample() rules. Not Gymnasium."""

from __future__ import annotations

import numpy as np

__all__ = ["Space", "Discrete", "Box", "Dict", "MultiDiscrete", "Tuple"]


class Space:
    """gymnasium.spaces.Space: shape, dtype, a lazily seeded np_random, seed(), `in`."""

    def __init__(self, shape=None, dtype=None, seed=None):
        self._shape = None if shape is None else tuple(int(d) for d in shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        return self._np_random

    @property
    def shape(self):
        return self._shape

    @property
    def is_np_flattenable(self):
        raise NotImplementedError

    def seed(self, seed=None):
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self, mask=None):
        raise NotImplementedError

    def contains(self, x):
        raise NotImplementedError

    def __contains__(self, x):
        return self.contains(x)


class Discrete(Space):
    def __init__(self, n, seed=None, start=0):
        assert np.issubdtype(type(n), np.integer), f"stand-in Discrete: n must be an integer, got {type(n)}"
        assert n > 0, f"stand-in Discrete: n must be positive, got {n}"
        self.n = np.int64(n)
        self.start = np.int64(start)
        super().__init__((), np.int64, seed)

    @property
    def is_np_flattenable(self):
        return True

    def sample(self, mask=None):
        return self.start + self.np_random.integers(self.n)

    def contains(self, x):
        if isinstance(x, int):
            as_int64 = np.int64(x)
        elif isinstance(x, (np.generic, np.ndarray)) and (np.issubdtype(x.dtype, np.integer) and x.shape == ()):
            as_int64 = np.int64(x)
        else:
            return False
        return bool(self.start <= as_int64 < self.start + self.n)

    def __eq__(self, other):
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start

    def __repr__(self):
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"


class Box(Space):
    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low) if np.shape(low) != () else np.shape(high)
        shape = tuple(int(d) for d in shape)
        self.low = np.full(shape, low, dtype=dtype) if np.isscalar(low) else np.asarray(low, dtype=dtype)
        self.high = np.full(shape, high, dtype=dtype) if np.isscalar(high) else np.asarray(high, dtype=dtype)
        if self.low.shape != shape or self.high.shape != shape:
            raise ValueError(f"Box: low {self.low.shape} / high {self.high.shape} do not match shape {shape}")
        super().__init__(shape, dtype, seed)

    @property
    def is_np_flattenable(self):
        return True

    def is_bounded(self, manner="both"):
        below = bool(np.all(self.low > -np.inf))
        above = bool(np.all(self.high < np.inf))
        return {"both": below and above, "below": below, "above": above}[manner]

    def sample(self, mask=None):
        low, high = self.low.astype(np.float64), self.high.astype(np.float64)
        out = np.empty(self.shape)
        bounded = np.isfinite(low) & np.isfinite(high)
        out[bounded] = self.np_random.uniform(low[bounded], high[bounded])
        out[~bounded] = self.np_random.normal(size=int((~bounded).sum()))
        return np.clip(out, low, high).astype(self.dtype)

    def contains(self, x):
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(
            np.can_cast(x.dtype, self.dtype)
            and x.shape == self.shape
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    def __eq__(self, other):
        return (
            isinstance(other, Box)
            and self.shape == other.shape
            and self.dtype == other.dtype
            and np.allclose(self.low, other.low)
            and np.allclose(self.high, other.high)
        )


class MultiDiscrete(Space):
    def __init__(self, nvec, dtype=np.int64, seed=None, start=None):
        self.nvec = np.array(nvec, dtype=dtype, copy=True)
        self.start = np.zeros(self.nvec.shape, dtype=dtype) if start is None else np.array(start, dtype=dtype)
        assert self.start.shape == self.nvec.shape and (self.nvec > 0).all()
        super().__init__(self.nvec.shape, dtype, seed)

    @property
    def is_np_flattenable(self):
        return True

    def sample(self, mask=None):
        return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype) + self.start

    def contains(self, x):
        if isinstance(x, (list, tuple)):
            x = np.array(x)
        return bool(
            isinstance(x, np.ndarray)
            and x.shape == self.shape
            and x.dtype != object
            and np.all(self.start <= x)
            and np.all(x - self.start < self.nvec)
        )

    def __eq__(self, other):
        return (
            isinstance(other, MultiDiscrete)
            and self.dtype == other.dtype
            and np.all(self.nvec == other.nvec)
            and np.all(self.start == other.start)
        )


class Tuple(Space):
    def __init__(self, spaces, seed=None):
        self.spaces = tuple(spaces)
        for s in self.spaces:
            assert isinstance(s, Space), f"stand-in space: {s!r} is not a Space"
        super().__init__(None, None, seed)

    @property
    def is_np_flattenable(self):
        return all(s.is_np_flattenable for s in self.spaces)

    def seed(self, seed=None):
        super().seed(seed)
        return [s.seed(None if seed is None else seed + i)[0] for i, s in enumerate(self.spaces)]

    def sample(self, mask=None):
        return tuple(s.sample() for s in self.spaces)

    def contains(self, x):
        if isinstance(x, (list, np.ndarray)):
            x = tuple(x)
        return isinstance(x, tuple) and len(x) == len(self.spaces) and all(s.contains(v) for s, v in zip(self.spaces, x))

    def __getitem__(self, index):
        return self.spaces[index]

    def __len__(self):
        return len(self.spaces)

    def __eq__(self, other):
        return isinstance(other, Tuple) and self.spaces == other.spaces


class Dict(Space):
    def __init__(self, spaces=None, seed=None, **spaces_kwargs):
        spaces = dict(spaces or {}, **spaces_kwargs)
        try:
            spaces = dict(sorted(spaces.items()))  # Gymnasium sorts a dict's keys
        except TypeError:
            pass
        self.spaces = spaces
        for s in self.spaces.values():
            assert isinstance(s, Space), f"stand-in space: {s!r} is not a Space"
        super().__init__(None, None, seed)

    @property
    def is_np_flattenable(self):
        return all(s.is_np_flattenable for s in self.spaces.values())

    def seed(self, seed=None):
        super().seed(seed)
        return [s.seed(None if seed is None else seed + i)[0] for i, s in enumerate(self.spaces.values())]

    def sample(self, mask=None):
        return {k: s.sample() for k, s in self.spaces.items()}

    def contains(self, x):
        return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(x[k] in s for k, s in self.spaces.items())

    def __getitem__(self, key):
        return self.spaces[key]

    def keys(self):
        return self.spaces.keys()

    def __eq__(self, other):
        return isinstance(other, Dict) and self.spaces == other.spaces
