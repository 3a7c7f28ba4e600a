"""TEST-ONLY STAND-IN for gymnasium.vector (see ../../README.md): the VectorEnv base class's
seeding part and AutoresetMode, nothing else (no SyncVectorEnv, AsyncVectorEnv, utils)."""

from __future__ import annotations

from enum import Enum

import numpy as np

__all__ = ["AutoresetMode", "VectorEnv"]


class AutoresetMode(Enum):
    """The autoreset modes of Gymnasium 1.1+."""

    NEXT_STEP = "NextStep"
    SAME_STEP = "SameStep"
    DISABLED = "Disabled"


class VectorEnv:
    """gymnasium.vector.VectorEnv's attributes and seeding: reset(seed=...) reseeds np_random."""

    metadata: dict = {}
    spec = None
    render_mode = None
    closed = False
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

    @property
    def unwrapped(self):
        return self

    def close(self, **kwargs):
        self.closed = True
