"""make_vec against N single environments (every id, the DLP ones included): same arrays,
Gymnasium's next-step autoreset; vector environments pickle and continue bit for bit."""

import copy
import multiprocessing
import pickle

import numpy as np
import pytest

import pqrl
from conftest import real_gymnasium_or_skip


SMALL = {"SL-DLP-v0": {"bits": 16}, "Cliffwalk-DLP-v0": {"bits": 16, "horizon": 30}, "Deterministic-DLP-v0": {"bits": 16, "k": 3}}
VECTOR_IDS = ["CartPole-v1", "Acrobot-v1", "CognitiveRadio", "SL-DLP-v0", "Cliffwalk-DLP-v0", "Deterministic-DLP-v0"]


def row(obs, i):
    """Copy i of a vector observation, in the single environment's form."""
    if isinstance(obs, dict):
        return {"x": obs["x"][i], "bits": obs["bits"][i], "label": int(obs["label"][i])}
    return obs[i]


def same(a, b):
    """Bit-identical observations (arrays by bytes and dtype, ints by type and value)."""
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    return type(a) is type(b) and a == b


def same_vector_obs(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    return same(a, b)


@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_vector_env_equals_single_envs_with_next_step_autoreset(env_id):
    n = 4
    vec = pqrl.make_vec(env_id, n, **SMALL.get(env_id, {}))
    assert getattr(vec.metadata["autoreset_mode"], "value", vec.metadata["autoreset_mode"]) == "NextStep"  # the enum with gymnasium
    singles = [pqrl.make(env_id, **SMALL.get(env_id, {})) for _ in range(n)]
    obs, _ = vec.reset(seed=10)
    assert obs in vec.observation_space
    for i, e in enumerate(singles):
        assert same(row(obs, i), e.reset(seed=10 + i)[0])
    done = [False] * n
    rng = np.random.default_rng(0)
    ended = 0
    for _ in range(300 if env_id.endswith("-DLP-v0") else 700):
        actions = rng.integers(0, vec.single_action_space.n, n)
        o, r, te, tr, info = vec.step(actions)
        assert te.dtype == bool and tr.dtype == bool and r.shape == (n,) and r.dtype == np.float64
        assert o in vec.observation_space and isinstance(info, dict)
        for i, e in enumerate(singles):
            if done[i]:
                want_o, want = e.reset()[0], (0.0, False, False)
                ended += 1
            else:
                want_o, *want = e.step(int(actions[i]))[:4]
                want = tuple(want)
            assert same(row(o, i), want_o) and (r[i], te[i], tr[i]) == want
            done[i] = bool(te[i] or tr[i])
    assert ended > 0


def test_dlp_vector_observations_are_the_batched_single_space():
    vec = pqrl.make_vec("SL-DLP-v0", 3, seed=1, bits=70)  # x beyond 64 bits: Python ints
    single = vec.single_observation_space
    assert set(vec.observation_space.keys()) == {"x", "bits", "label"}
    assert len(vec.observation_space["x"]) == 3 and all(s == single["x"] for s in vec.observation_space["x"])
    assert vec.observation_space["bits"].shape == (3, 70) and vec.observation_space["label"].shape == (3,)
    obs, _ = vec.reset(seed=0)
    assert isinstance(obs["x"], tuple) and all(type(x) is int for x in obs["x"]) and max(obs["x"]) >= 1 << 64
    assert obs["bits"].dtype == np.float64 and obs["label"].dtype == np.int64
    for x, bits in zip(obs["x"], obs["bits"]):
        assert int("".join(str(int(b)) for b in bits), 2) == x
    assert vec.action_space.contains(vec.action_space.sample()) and vec.action_space.shape == (3,)
    # As from a single DLP environment, the record of discrete logs is not reachable.
    names = set(dir(vec)) | set(dir(vec._core))
    assert not any("log" in n.lower() or "record" in n.lower() or "oracle" in n.lower() for n in names)


def test_bad_actions_raise_and_move_no_copy():
    vec = pqrl.make_vec("CartPole-v1", 2, seed=0)
    with pytest.raises(ValueError, match="2 actions"):
        vec.step(np.array([0, 1, 0]))
    twin = pickle.loads(pickle.dumps(vec))
    with pytest.raises(IndexError, match="action 2 of copy 1"):
        vec.step(np.array([0, 2]))
    assert same_vector_obs(vec.step(np.array([1, 0]))[0], twin.step(np.array([1, 0]))[0])
    with pytest.raises(ValueError, match="Pong-v5"):
        pqrl.make_vec("Pong-v5", 2)
    with pytest.raises(ValueError, match="num_envs 0"):
        pqrl.make_vec("SL-DLP-v0", 0)


@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_vector_env_pickles_and_continues_bit_identically(env_id):
    n = 3
    vec = pqrl.make_vec(env_id, n, seed=7, **SMALL.get(env_id, {}))
    rng = np.random.default_rng(1)
    for _ in range(25):  # mid-episode, some copies past an end (a pending autoreset)
        vec.step(rng.integers(0, 2, n))
    vec.reset()  # a reset without seed is part of the journal too
    for _ in range(40):
        vec.step(rng.integers(0, 2, n))
    copies = [pickle.loads(pickle.dumps(vec)), copy.deepcopy(vec)]
    for twin in copies:
        assert type(twin) is pqrl.VectorEnv and twin.num_envs == n
    actions = [rng.integers(0, 2, n) for _ in range(60)]
    want = [vec.step(a) for a in actions] + [vec.reset()[0]]
    for twin in copies:
        got = [twin.step(a) for a in actions] + [twin.reset()[0]]
        for w, g in zip(want[:-1], got[:-1]):
            assert same_vector_obs(w[0], g[0])
            assert all(x.tobytes() == y.tobytes() for x, y in zip(w[1:4], g[1:4]))
        assert same_vector_obs(want[-1], got[-1])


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
    gymnasium = real_gymnasium_or_skip()
    env = gymnasium.vector.AsyncVectorEnv([lambda: pqrl.make("CartPole-v1")] * 2)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (2, 4)
    env.close()


@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_make_vec_equals_gymnasiums_sync_vector_env(env_id):
    """make_vec is Gymnasium's own vectorisation of the single environment, run in C++."""
    gymnasium = real_gymnasium_or_skip()
    from gymnasium.vector.utils import batch_space

    n, options = 3, SMALL.get(env_id, {})
    vec = pqrl.make_vec(env_id, n, **options)
    ref = gymnasium.vector.SyncVectorEnv([lambda: pqrl.make(env_id, **options)] * n)
    assert vec.observation_space == batch_space(vec.single_observation_space, n)
    assert vec.action_space == ref.action_space
    assert same_vector_obs(vec.reset(seed=4)[0], ref.reset(seed=4)[0])
    rng = np.random.default_rng(2)
    for _ in range(200):
        a = rng.integers(0, 2, n)
        got, want = vec.step(a), ref.step(a)
        assert same_vector_obs(got[0], want[0])
        assert all(x.tobytes() == y.tobytes() and x.dtype == y.dtype for x, y in zip(got[1:4], want[1:4]))


def test_gymnasium_vector_wrappers_accept_make_vec():
    """RecordEpisodeStatistics (it checks the autoreset mode) reports the episodes as they ran."""
    gymnasium = real_gymnasium_or_skip()
    n = 3
    vec = gymnasium.wrappers.vector.RecordEpisodeStatistics(pqrl.make_vec("CartPole-v1", n))
    vec.reset(seed=0)
    rng = np.random.default_rng(3)
    returns, recorded, running = [], [], np.zeros(n)
    for _ in range(300):
        _, r, te, tr, info = vec.step(rng.integers(0, 2, n))
        running += r
        for i in np.flatnonzero(te | tr):
            returns.append(running[i])
            running[i] = 0.0
        if "episode" in info:
            recorded += info["episode"]["r"][info["_episode"]].tolist()
    assert returns and sorted(recorded) == sorted(returns)


def test_reset_takes_a_seed_per_copy_as_gymnasium():
    n = 3
    vec = pqrl.make_vec("MountainCar-v0", n)
    singles = [pqrl.make("MountainCar-v0") for _ in range(n)]
    obs, _ = vec.reset(seed=[5, 9, 2])
    assert all(same(obs[i], e.reset(seed=s)[0]) for i, (e, s) in enumerate(zip(singles, [5, 9, 2])))
    for _ in range(3):
        vec.step(np.zeros(n, dtype=np.int64))
        for e in singles:
            e.step(0)
    obs, _ = vec.reset(seed=[None, 4, None])  # None: that copy continues its stream
    want = [singles[0].reset()[0], singles[1].reset(seed=4)[0], singles[2].reset()[0]]
    assert all(same(obs[i], want[i]) for i in range(n))
    with pytest.raises(ValueError, match="2 seeds for 3 copies"):
        vec.reset(seed=[1, 2])
    with pytest.raises(ValueError, match="exceeds 2\\*\\*64"):
        vec.reset(seed=2**64 - 2)
