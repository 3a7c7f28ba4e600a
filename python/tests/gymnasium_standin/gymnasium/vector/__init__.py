"""TEST-ONLY STAND-IN for gymnasium.vector (see ../../README.md): the VectorEnv base class's
seeding part and AutoresetMode, nothing else (no SyncVectorEnv, AsyncVectorEnv, utils)."""

from __future__ import annotations

from enum import Enum

from .. import _Seeding

__all__ = ["AutoresetMode", "VectorEnv"]


class AutoresetMode(Enum):
    """The autoreset modes of Gymnasium 1.1+."""

    NEXT_STEP = "NextStep"
    SAME_STEP = "SameStep"
    DISABLED = "Disabled"


class VectorEnv(_Seeding):
    """gymnasium.vector.VectorEnv's attributes and seeding: reset(seed=...) reseeds np_random."""

    metadata: dict = {}
    spec = None
    render_mode = None
    closed = False

    @property
    def unwrapped(self):
        return self

    def close(self, **kwargs):
        self.closed = True
