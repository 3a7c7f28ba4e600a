"""make_vec against N single environments: same arrays, Gymnasium's next-step autoreset."""

import multiprocessing
import pickle

import numpy as np
import pytest

import pqrl


@pytest.mark.parametrize("env_id", ["CartPole-v1", "Acrobot-v1", "CognitiveRadio"])
def test_vector_env_equals_single_envs_with_next_step_autoreset(env_id):
    n = 4
    vec = pqrl.make_vec(env_id, n)
    assert vec.metadata["autoreset_mode"] == "NextStep"
    singles = [pqrl.make(env_id) for _ in range(n)]
    obs, _ = vec.reset(seed=10)
    assert obs.shape == (n,) + vec.single_observation_space.shape and obs.dtype == np.float64
    for i, e in enumerate(singles):
        assert obs[i].tobytes() == e.reset(seed=10 + i)[0].tobytes()
    done = [False] * n
    rng = np.random.default_rng(0)
    ended = 0
    for _ in range(700):
        actions = rng.integers(0, vec.single_action_space.n, n)
        o, r, te, tr, info = vec.step(actions)
        assert te.dtype == bool and tr.dtype == bool and r.shape == (n,)
        for i, e in enumerate(singles):
            if done[i]:
                want_o, want = e.reset()[0], (0.0, False, False)
                ended += 1
            else:
                want_o, *want = e.step(int(actions[i]))[:4]
                want = tuple(want)
            assert o[i].tobytes() == want_o.tobytes() and (r[i], te[i], tr[i]) == want
            done[i] = bool(te[i] or tr[i])
    assert ended > 0


def test_vector_env_rejects_dlp_and_bad_actions():
    with pytest.raises(ValueError, match="SL-DLP-v0"):
        pqrl.make_vec("SL-DLP-v0", 2)
    vec = pqrl.make_vec("CartPole-v1", 2, seed=0)
    with pytest.raises(ValueError, match="2 actions"):
        vec.step(np.array([0, 1, 0]))


def _rollout(env):
    total = 0.0
    for a in [0, 1] * 20:
        _, r, te, tr, _ = env.step(a)
        total += r
        if te or tr:
            break
    return total, env.unwrapped.state.tolist()


def test_environments_pickle_into_worker_processes():
    envs = [pqrl.make("CartPole-v1") for _ in range(3)]
    for i, e in enumerate(envs):
        e.reset(seed=i)
    want = [_rollout(pickle.loads(pickle.dumps(e))) for e in envs]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        got = pool.map(_rollout, envs)
    assert got == want


def test_gymnasium_async_vector_env():
    gymnasium = pytest.importorskip("gymnasium", reason="the gymnasium package is not installed")
    env = gymnasium.vector.AsyncVectorEnv([lambda: pqrl.make("CartPole-v1")] * 2)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (2, 4)
    env.close()
