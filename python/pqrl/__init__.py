"""pqrl: parametrized quantum policies for reinforcement learning and the discrete-log
learning separations (Jerbi et al., NeurIPS 2021), over pqrl's C++ library.

- Environments with Gymnasium's API: :func:`make`, :data:`registry`, the classes in
  :mod:`pqrl.envs`; :func:`make_vec` steps N copies in one C++ call.
- PQC policies: :class:`PqcPolicy` (presets of the paper's Tables 2-3 or model files).
- Number theory with Python ints of any size: :func:`isprime`, :func:`prime`,
  :func:`generator`, :func:`dlog`, :func:`label`, :func:`sample_concept`.
- Training and experiments: :func:`run_spec` / :class:`RunSpec` (the paper's settings,
  shared with `pqrl train`), :func:`paper_settings`, :func:`train`, :func:`separation`.
"""

from ._pqrl import Rng, derive_seed
from .envs import (
    AcrobotEnv,
    CartPoleEnv,
    CliffwalkDlpEnv,
    CliffwalkPqcEnv,
    CognitiveRadioEnv,
    DeterministicDlpEnv,
    EnvSpec,
    MountainCarEnv,
    SlDlpEnv,
    SlPqcEnv,
    make,
    registry,
)
from .number_theory import dlog, generator, isprime, label, prime, sample_concept
from .policies import PqcPolicy, preset_info, preset_model, preset_names
from .spaces import HAVE_GYMNASIUM
from .training import RunSpec, paper_settings, run_spec, separation, train
from .vector import VectorEnv, make_vec

__version__ = "0.1.0"

__all__ = [
    "AcrobotEnv",
    "CartPoleEnv",
    "CliffwalkDlpEnv",
    "CliffwalkPqcEnv",
    "CognitiveRadioEnv",
    "DeterministicDlpEnv",
    "EnvSpec",
    "HAVE_GYMNASIUM",
    "MountainCarEnv",
    "PqcPolicy",
    "Rng",
    "RunSpec",
    "SlDlpEnv",
    "SlPqcEnv",
    "VectorEnv",
    "derive_seed",
    "dlog",
    "generator",
    "isprime",
    "label",
    "make",
    "make_vec",
    "paper_settings",
    "preset_info",
    "preset_model",
    "preset_names",
    "prime",
    "registry",
    "run_spec",
    "sample_concept",
    "separation",
    "train",
]
