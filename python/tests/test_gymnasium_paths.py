"""pqrl's Gymnasium code paths: spaces.py returning gymnasium.spaces objects, the classes
deriving from gymnasium.Env and seeding its np_random, every id registered with
gymnasium.register, the vector environments' MultiDiscrete / Tuple spaces. These run
whenever a gymnasium is importable: the real package, or (in CI, where it cannot be
installed) the test-only stand-in tests/gymnasium_standin, through test_gymnasium_standin.py."""

import pickle

import numpy as np
import pytest

import pqrl
from conftest import gymnasium_or_skip
from test_env_contract import IDS, SMALL, episode, fixed_actions, new, same_episode


@pytest.fixture(scope="module")
def gym():
    return gymnasium_or_skip()


def test_the_package_uses_the_importable_gymnasium(gym):
    assert pqrl.HAVE_GYMNASIUM and pqrl.spaces._gym is gym
    assert all(issubclass(cls, gym.Env) for cls in pqrl.registry.values())


@pytest.mark.parametrize("env_id", IDS)
def test_spaces_are_gymnasium_spaces(gym, env_id):
    env = new(env_id)
    assert isinstance(env, gym.Env)
    assert type(env.action_space) is gym.spaces.Discrete and env.action_space.start == 0
    o = env.observation_space
    if env_id.endswith("-DLP-v0"):
        assert type(o) is gym.spaces.Dict and set(o.keys()) == {"x", "bits", "label"}
        assert isinstance(o["x"], gym.spaces.Space) and type(o["bits"]) is gym.spaces.Box
        assert type(o["label"]) is gym.spaces.Discrete and o["label"].start == -1 and o["label"].n == 3
    else:
        assert type(o) is gym.spaces.Box and o.dtype == np.float64
    obs, _ = env.reset(seed=1)
    assert o.contains(obs) and o.contains(o.sample())
    env.action_space.seed(3)
    first = [env.action_space.sample() for _ in range(5)]
    env.action_space.seed(3)
    assert [env.action_space.sample() for _ in range(5)] == first


@pytest.mark.parametrize("env_id", IDS)
def test_reset_seeds_gymnasiums_np_random(gym, env_id):
    env = new(env_id)
    env.reset(seed=5)
    assert env.np_random.random() == np.random.default_rng(5).random()  # Gymnasium's seeding.np_random(5)
    env.reset()  # no seed: the generator goes on
    assert env.np_random.random() == np.random.default_rng(5).random(2)[1]


@pytest.mark.parametrize("env_id", IDS)
def test_every_id_is_registered_and_gymnasium_make_builds_the_same_environment(gym, env_id):
    cls = pqrl.registry[env_id]
    spec = gym.registry["pqrl/" + env_id]
    assert spec.entry_point == f"pqrl.envs:{cls.__name__}"
    made = gym.make("pqrl/" + env_id, **SMALL.get(env_id, {}))
    assert type(made.unwrapped) is cls and made.unwrapped.spec.id == "pqrl/" + env_id
    actions = fixed_actions(made.unwrapped)
    assert same_episode(episode(made, 11, actions), episode(new(env_id), 11, actions))
    # An environment from gymnasium.make pickles (its spec is then Gymnasium's) and goes on alike.
    made.reset(seed=2)
    twin = pickle.loads(pickle.dumps(made.unwrapped))
    assert type(twin) is cls
    for a in actions:
        x, y = made.unwrapped.step(a), twin.step(a)
        assert x[1:4] == y[1:4] and pickle.dumps(x[0]) == pickle.dumps(y[0])
        if x[2] or x[3]:
            break


def test_integer_range_is_a_gymnasium_space_sampling_from_its_generator(gym):
    space = pqrl.spaces.IntegerRange(3, 2**100)
    assert isinstance(space, gym.spaces.Space)
    space.seed(1)
    first = [space.sample() for _ in range(20)]
    space.seed(1)
    assert [space.sample() for _ in range(20)] == first
    assert all(type(x) is int and 3 <= x <= 2**100 for x in first) and max(first) > 2**64
    assert space.contains(2**100) and not space.contains(2**100 + 1) and not space.contains(2.0)


def test_vector_spaces_are_gymnasium_spaces(gym):
    vec = pqrl.make_vec("CartPole-v1", 3, seed=0)
    assert type(vec.action_space) is gym.spaces.MultiDiscrete and vec.action_space.nvec.tolist() == [2, 2, 2]
    assert type(vec.observation_space) is gym.spaces.Box and vec.observation_space.shape == (3, 4)
    obs, *_ = vec.step(vec.action_space.sample())
    assert vec.observation_space.contains(obs)
    dlp = pqrl.make_vec("Cliffwalk-DLP-v0", 3, seed=0, bits=16, horizon=10)
    o = dlp.observation_space
    assert type(o) is gym.spaces.Dict and type(o["x"]) is gym.spaces.Tuple and len(o["x"]) == 3
    assert type(o["label"]) is gym.spaces.MultiDiscrete and o["label"].start.tolist() == [-1, -1, -1]
    for _ in range(30):
        obs, *_ = dlp.step(dlp.action_space.sample())
        assert o.contains(obs)


def test_vector_env_is_a_gymnasium_vector_env(gym):
    vec = pqrl.make_vec("Acrobot-v1", 2)
    assert isinstance(vec, gym.vector.VectorEnv)
    assert vec.metadata["autoreset_mode"] is gym.vector.AutoresetMode.NEXT_STEP
    vec.reset(seed=3)
    assert vec.np_random.random() == np.random.default_rng(3).random()
    vec.close()
    vec.close()
    assert vec.closed
