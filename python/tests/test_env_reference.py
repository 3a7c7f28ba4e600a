"""Trajectories from Python against independent truths: the C++ command line
(`pqrl env replay`), Gymnasium's own equations (the hex-float references of
tests/envs/classic_control_reference_test.cpp and the Python transcription
tests/envs/classic_control_reference.py), and for the DLP environments the concept
sampler and the labels computed by discrete logs."""

import contextlib
import importlib.util
import io
import pickle

import numpy as np
import pytest

import pqrl

CLASSIC = ["CartPole-v1", "MountainCar-v0", "Acrobot-v1", "CognitiveRadio", "SL-PQC", "Cliffwalk-PQC"]


def lcg_action(t, n):
    return ((t * 1103515245 + 12345) >> 8) % n


def bits(values):
    return [float(v).hex() for v in values]


@pytest.mark.parametrize("env_id", CLASSIC)
@pytest.mark.parametrize("seed", [0, 7])
def test_trajectory_is_bit_identical_to_the_cli(cli, env_id, seed):
    env = pqrl.make(env_id)
    n = int(env.action_space.n)
    actions = [lcg_action(t, n) for t in range(600)]
    obs0, _ = env.reset(seed=seed)
    # pqrl.make takes the library's defaults (Gymnasium's standard MountainCar reward, the
    # registry's channel count); the CLI's defaults follow `pqrl train`, so say them explicitly.
    extra = {"MountainCar-v0": ["--reward", "standard"],
             "CognitiveRadio": ["--channels", int(env.action_space.n)]}.get(env_id, [])
    lines = cli.json_lines("env", "replay", "--env", env_id, "--seed", seed, *extra,
                           "--actions", ",".join(map(str, actions)))
    assert lines
    for line, a in zip(lines, actions):
        obs, reward, terminated, truncated, _ = env.step(a)
        assert bits(obs) == bits(line["obs"])
        assert bits(env.unwrapped.state) == bits(line["state"])
        assert (reward, terminated, truncated) == (line["reward"], line["terminated"], line["truncated"])
    assert terminated or truncated or len(lines) == len(actions)


def run_from(env, start, steps, balance=False):
    """tests/envs/classic_control_reference_test.cpp's run_env: restart from the current
    state when an episode ends (here also at the time limit), so the dynamics run on."""
    env.unwrapped.state = start
    n = int(env.action_space.n)
    for t in range(steps):
        s = env.unwrapped.state
        a = (1 if s[2] + 0.5 * s[3] + 0.01 * s[0] + 0.1 * s[1] > 0 else 0) if balance else lcg_action(t, n)
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.unwrapped.state = env.unwrapped.state
    return list(env.unwrapped.state)


def test_gymnasium_reference_hex_floats():
    # The literals of classic_control_reference_test.cpp (Gymnasium's float64 arithmetic).
    h = float.fromhex
    cases = [
        ("CartPole-v1", [0.01, -0.02, 0.03, 0.04], 12, False,
         ["-0x1.71c6bf92e0a46p-7", "-0x1.ad89fc086aadbp-2", "0x1.5166491f19d4ap-4", "0x1.a995782de46aep-1"]),
        ("CartPole-v1", [0.01, -0.02, 0.03, 0.04], 500, True,
         ["0x1.504e04d1c8e53p+0", "-0x1.d44fc158095d8p-6", "-0x1.8f636eae5fe96p-8", "0x1.d5aea3fa8fae0p-3"]),
        ("MountainCar-v0", [-0.5, 0.0], 200, False, ["-0x1.17122bb23f380p-1", "0x1.c8e91705c9149p-11"]),
        ("Acrobot-v1", [0.05, -0.03, 0.02, -0.01], 500, False,
         ["-0x1.946656c13a886p-3", "0x1.7a9c683807876p-2", "0x1.1f0aee161055ap+0", "-0x1.de5d992a8a456p+0"]),
        ("Acrobot-v1", [1.0, -2.0, 10.0, -25.0], 500, False,
         ["0x1.8025e95267680p-6", "-0x1.8af7bd2ee7270p-1", "-0x1.e8a07347177e3p+1", "0x1.14af338544a6cp+3"]),
    ]
    for env_id, start, steps, balance, want in cases:
        got = run_from(pqrl.make(env_id), start, steps, balance)
        assert bits(got) == bits([h(w) for w in want]), env_id


@pytest.fixture(scope="module")
def transcription(root):
    path = root / "tests" / "envs" / "classic_control_reference.py"
    spec = importlib.util.spec_from_file_location("classic_control_reference", path)
    module = importlib.util.module_from_spec(spec)
    with contextlib.redirect_stdout(io.StringIO()):  # the script prints its literals on import
        spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("env_id,name", [("CartPole-v1", "cartpole"), ("MountainCar-v0", "mountaincar"), ("Acrobot-v1", "acrobot")])
def test_episodes_from_seeded_resets_follow_gymnasiums_equations(transcription, env_id, name):
    step = getattr(transcription, name)
    env = pqrl.make(env_id)
    rng = np.random.default_rng(3)
    for seed in range(5):
        env.reset(seed=seed)
        s = list(env.unwrapped.state)
        for _ in range(env.spec.max_episode_steps):
            a = int(rng.integers(env.action_space.n))
            obs, _, terminated, truncated, _ = env.step(a)
            s = step(s, a)
            assert bits(env.unwrapped.state) == bits(s)
            if env_id == "CartPole-v1":  # Gymnasium's float32 observation, widened
                assert bits(obs) == bits(np.asarray(s, dtype=np.float32).astype(np.float64))
            if terminated or truncated:
                break


def test_sl_dlp_follows_the_concept_sampler_and_the_labels():
    env = pqrl.make("SL-DLP-v0", bits=20, horizon=6, instance_seed=3)
    p, g, s = env.p, env.g, env.spec.kwargs["s"]
    rng = np.random.default_rng(0)
    for seed in (1, 2):
        xs, labels = pqrl.sample_concept(p, g, s, 6, seed=seed)
        obs, _ = env.reset(seed=seed)
        for t in range(6):
            assert obs["x"] == xs[t] and obs["label"] == 0
            assert labels[t] == pqrl.label(p, g, s, xs[t])  # by a discrete log
            a = int(rng.integers(2))
            obs, reward, terminated, _, _ = env.step(a)
            assert reward == (1.0 if (labels[t] == 1) == (a == 0) else -1.0)
        assert terminated


def test_deterministic_dlp_shows_true_labels_and_rewards_the_test_state():
    env = pqrl.make("Deterministic-DLP-v0", bits=20, k=5, instance_seed=1)
    p, g, s = env.p, env.g, env.spec.kwargs["s"]
    obs, _ = env.reset(seed=9)
    for _ in range(5):
        assert obs["label"] == pqrl.label(p, g, s, obs["x"])
        obs, reward, terminated, truncated, _ = env.step(0)
        assert reward == 0.0
    assert obs["label"] == 0 and obs["x"] != 0  # the test state, unlabelled
    right = 0 if pqrl.label(p, g, s, obs["x"]) == 1 else 1
    obs, reward, terminated, truncated, _ = env.step(right)
    assert reward == 1.0 and truncated and not terminated


def test_cliffwalk_dlp_walks_the_cliff_in_natural_order():
    env = pqrl.make("Cliffwalk-DLP-v0", bits=16, delta=0.0, instance_seed=2)
    p, g, s = env.p, env.g, env.spec.kwargs["s"]
    obs, _ = env.reset(seed=5)
    x = obs["x"]
    for _ in range(40):
        right = 0 if pqrl.label(p, g, s, x) == 1 else 1
        obs, reward, terminated, _, _ = env.step(right)
        assert reward == 0.0 and not terminated and obs["x"] == (x % (p - 1)) + 1
        x = obs["x"]
    wrong = 1 if pqrl.label(p, g, s, x) == 1 else 0
    obs, reward, terminated, _, _ = env.step(wrong)
    assert reward == -1.0 and terminated


@pytest.mark.parametrize("env_id", list(pqrl.registry))
def test_pickled_copies_continue_bit_identically(env_id):
    options = {"bits": 16, "k": 4} if env_id == "Deterministic-DLP-v0" else ({"bits": 16} if "DLP" in env_id else {})
    env = pqrl.make(env_id, **options)
    env.reset(seed=21)
    n = int(env.action_space.n)
    for t in range(3):
        _, _, te, tr, _ = env.step(lcg_action(t, n))
        if te or tr:
            env.reset()
    copy = pickle.loads(pickle.dumps(env))
    for t in range(3, 80):
        a = lcg_action(t, n)
        x, y = env.step(a), copy.step(a)
        assert pickle.dumps(x[1:]) == pickle.dumps(y[1:])
        if isinstance(x[0], dict):
            assert x[0]["x"] == y[0]["x"] and x[0]["label"] == y[0]["label"]
        else:
            assert bits(x[0]) == bits(y[0])
        if x[2] or x[3]:
            assert bits(env.reset()[0]["bits"] if "DLP" in env_id else env.reset()[0]) == bits(
                copy.reset()[0]["bits"] if "DLP" in env_id else copy.reset()[0]
            )


def test_dlp_records_of_logs_are_not_reachable():
    env = pqrl.make("SL-DLP-v0", bits=16)
    env.reset(seed=1)
    names = set(dir(env)) | set(dir(env._core))
    assert not any("log" in n.lower() or "record" in n.lower() or "oracle" in n.lower() for n in names)
