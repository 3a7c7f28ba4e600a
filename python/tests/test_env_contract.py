"""Gymnasium's environment contract, written from the documentation of Gymnasium's
environment checker (gymnasium.utils.env_checker), for every registered environment.
When the gymnasium package is importable, its check_env must pass too."""

import inspect
import math

import numpy as np
import pytest

import pqrl
from conftest import real_gymnasium_or_skip

SMALL = {"SL-DLP-v0": {"bits": 16}, "Cliffwalk-DLP-v0": {"bits": 16, "horizon": 50}, "Deterministic-DLP-v0": {"bits": 16, "k": 4}}
IDS = list(pqrl.registry)


def new(env_id):
    return pqrl.make(env_id, **SMALL.get(env_id, {}))


def same_obs(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same_obs(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    return type(a) is type(b) and a == b


def episode(env, seed, actions):
    steps = [env.reset(seed=seed)[0]]
    for a in actions:
        obs, r, te, tr, _ = env.step(a)
        steps.append((obs, r, te, tr))
        if te or tr:
            break
    return steps


def same_episode(x, y):
    if len(x) != len(y) or not same_obs(x[0], y[0]):
        return False
    return all(same_obs(a[0], b[0]) and a[1:] == b[1:] for a, b in zip(x[1:], y[1:]))


def fixed_actions(env, n=60, seed=5):
    rng = np.random.default_rng(seed)
    return [int(a) for a in rng.integers(0, int(env.action_space.n), size=n)]


@pytest.mark.parametrize("env_id", IDS)
def test_spaces_are_valid(env_id):
    env = new(env_id)
    a = env.action_space
    assert int(a.start) == 0 and int(a.n) >= 2
    assert a.contains(a.sample()) and not a.contains(int(a.n)) and not a.contains(-1)
    o = env.observation_space
    if env_id.endswith("-DLP-v0"):
        assert set(o.keys()) == {"x", "bits", "label"}
        assert o["bits"].shape == (env.p.bit_length(),) and o["bits"].dtype == np.float64
    else:
        assert o.dtype == np.float64 and o.shape == o.low.shape == o.high.shape and len(o.shape) == 1
        assert np.all(o.low <= o.high)
    assert o.contains(o.sample())


@pytest.mark.parametrize("env_id", IDS)
def test_reset_returns_obs_in_space_and_info(env_id):
    env = new(env_id)
    result = env.reset(seed=3)
    assert isinstance(result, tuple) and len(result) == 2
    obs, info = result
    assert isinstance(info, dict)
    assert obs in env.observation_space
    if isinstance(obs, dict):
        assert isinstance(obs["x"], int) and obs["bits"].dtype == np.float64
        assert int("".join(str(int(b)) for b in obs["bits"]), 2) == obs["x"]
    else:
        assert obs.dtype == np.float64


@pytest.mark.parametrize("env_id", IDS)
def test_reset_signature_and_seeding(env_id):
    env = new(env_id)
    params = inspect.signature(env.reset).parameters
    assert params["seed"].default is None and params["seed"].kind is inspect.Parameter.KEYWORD_ONLY
    assert params["options"].default is None
    actions = fixed_actions(env)
    first = episode(env, 11, actions)
    assert same_episode(first, episode(new(env_id), 11, actions))
    assert same_episode(first, episode(env, 11, actions))  # the same env, reseeded
    others = [episode(env, seed, actions) for seed in (12, 13, 14)]
    # CognitiveRadio and Cliffwalk-PQC are deterministic by definition (their reset ignores
    # the seed: envs/cognitive_radio.hpp, envs/cliffwalk_pqc.hpp).
    if env_id not in ("CognitiveRadio", "Cliffwalk-PQC"):
        assert not all(same_episode(first, o) for o in others)
    env.reset(options={})
    obs, _ = env.reset(seed=None, options={})  # continues the seeded stream
    assert obs in env.observation_space


@pytest.mark.parametrize("env_id", IDS)
def test_step_returns_five_values(env_id):
    env = new(env_id)
    env.reset(seed=2)
    for a in fixed_actions(env, 30):
        result = env.step(a)
        assert isinstance(result, tuple) and len(result) == 5
        obs, reward, terminated, truncated, info = result
        assert obs in env.observation_space
        assert isinstance(terminated, bool) and isinstance(truncated, bool)
        assert isinstance(reward, float) and math.isfinite(reward)
        assert isinstance(info, dict)
        if terminated or truncated:
            env.reset()


@pytest.mark.parametrize("env_id", IDS)
def test_step_after_the_end_raises_and_close_twice(env_id):
    env = new(env_id)
    with pytest.raises(RuntimeError):
        env.step(0)  # before any reset
    env.reset(seed=4)
    for _ in range(100000):
        _, _, terminated, truncated, _ = env.step(int(env.action_space.sample()))
        if terminated or truncated:
            break
    assert terminated or truncated
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    with pytest.raises(IndexError):
        env.reset(seed=4)
        env.step(int(env.action_space.n))
    env.close()
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_attributes(env_id):
    env = new(env_id)
    assert env.render_mode is None and env.unwrapped is env and env.render() is None
    assert env.spec.id == env_id and env.spec.make().spec == env.spec
    assert "render_modes" in env.metadata


def test_make_rejects_unknown_ids_and_options():
    with pytest.raises(ValueError, match="Pong-v5"):
        pqrl.make("Pong-v5")
    with pytest.raises(TypeError, match="frobnicate"):
        pqrl.make("CartPole-v1", frobnicate=1)
    with pytest.raises(TypeError, match="frobnicate"):
        pqrl.make("SL-DLP-v0", frobnicate=1)
    with pytest.raises(ValueError, match="seed -1"):
        pqrl.make("CartPole-v1").reset(seed=-1)


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_check_env(env_id):
    gymnasium = real_gymnasium_or_skip()
    from gymnasium.utils.env_checker import check_env

    check_env(new(env_id), skip_render_check=True)
    assert gymnasium.make("pqrl/" + env_id, **SMALL.get(env_id, {})) is not None
