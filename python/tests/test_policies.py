"""PQC policies from Python against `pqrl pqc eval --json` (to 1e-12), and the batched
evaluations against the single ones."""

import json

import numpy as np
import pytest

import pqrl

CASES = [
    ("cartpole-softmax", 5, [0.1, -0.2, 0.3, 0.4], 1),
    ("cartpole-raw", 1, [0.5, 0.2, -0.3, 0.1], 0),
    ("mountaincar-softmax", 4, [-0.5, 0.02], 2),
    ("acrobot-raw", 2, [0.1, 0.2, 0.3, -0.4, 0.5, -0.6], 1),
    ("acrobot-softmax", 5, [0.1, 0.2, 0.3, -0.4, 0.5, -0.6], 2),
]


@pytest.mark.parametrize("preset,depth,s,action", CASES)
@pytest.mark.parametrize("init_seed", [0, 3])
def test_probabilities_and_gradients_equal_pqc_eval(cli, preset, depth, s, action, init_seed):
    want = cli.json(
        "pqc", "eval", "--preset", preset, "--depth", depth, "--input", ",".join(map(str, s)),
        "--action", action, "--init-seed", init_seed, "--json",
    )
    policy = pqrl.PqcPolicy(preset, depth=depth, init_seed=init_seed)
    assert policy.num_parameters == want["num_params"]
    np.testing.assert_allclose(policy.probabilities(np.array(s)), want["probabilities"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(policy.expectations(np.array(s)), want["expectations"], rtol=0, atol=1e-12)
    log_prob, grad = policy.log_prob_and_grad(np.array(s), action)
    assert abs(log_prob - want["log_prob"]) <= 1e-12
    by_group = policy.split(grad)
    for group, values in want["grad_log_prob"].items():
        if values:
            np.testing.assert_allclose(by_group[group], values, rtol=0, atol=1e-12)


def test_parameters_by_group_round_trip_through_a_params_file(cli, tmp_path):
    policy = pqrl.PqcPolicy("cartpole-softmax", depth=1)
    rng = np.random.default_rng(1)
    for group in ("phi", "theta", "lambda", "w"):
        policy.set_params(group, rng.uniform(-1, 1, policy.get_params(group).size))
    params = {g: policy.get_params(g).tolist() for g in ("phi", "theta", "lambda", "w")}
    path = tmp_path / "params.json"
    path.write_text(json.dumps(params))
    s = [0.3, -0.1, 0.2, 0.05]
    want = cli.json("pqc", "eval", "--preset", "cartpole-softmax", "--depth", 1, "--params", path,
                    "--input", ",".join(map(str, s)), "--json")
    np.testing.assert_allclose(policy.probabilities(np.array(s)), want["probabilities"], rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="phi"):
        policy.set_params("phi", [1.0])
    with pytest.raises(KeyError, match="weights"):
        policy.get_params("weights")


def test_model_file_and_preset_agree(tmp_path):
    path = tmp_path / "model.json"
    path.write_text(json.dumps(pqrl.preset_model("mountaincar-raw", 6)))
    a = pqrl.PqcPolicy("mountaincar-raw", depth=6, init_seed=4)
    b = pqrl.PqcPolicy(model=str(path), init_seed=4)
    s = np.array([-0.4, 0.01])
    assert a.probabilities(s).tobytes() == b.probabilities(s).tobytes()


def test_batched_evaluations_equal_the_single_ones():
    policy = pqrl.PqcPolicy("cartpole-softmax", depth=5, init_seed=2)
    rng = np.random.default_rng(0)
    inputs = rng.uniform(-1, 1, (50, 4))
    actions = rng.integers(0, 2, 50)
    probs = policy.probabilities_batch(inputs)
    log_probs, grads = policy.grad_log_prob_batch(inputs, actions)
    assert probs.shape == (50, 2) and grads.shape == (50, policy.num_parameters)
    for i in range(50):
        assert probs[i].tobytes() == policy.probabilities(inputs[i]).tobytes()
        lp, g = policy.log_prob_and_grad(inputs[i], actions[i])
        assert log_probs[i] == lp and grads[i].tobytes() == g.tobytes()
    with pytest.raises(ValueError, match="4 columns"):
        policy.probabilities_batch(np.zeros((3, 5)))


def test_grad_log_prob_batch_runs_every_softmax_row_batched_with_the_same_bits():
    # 77 rows: two full blocks of 32 lanes of the batched simulator and a partial one.
    for name in ("cartpole-softmax", "mountaincar-softmax"):
        policy = pqrl.PqcPolicy(name, init_seed=3)
        policy.beta = 1.7
        rng = np.random.default_rng(1)
        inputs = rng.uniform(-2, 2, (77, policy.input_dim))
        actions = rng.integers(0, policy.num_actions, 77)
        log_probs, grads = policy.grad_log_prob_batch(inputs, actions)
        probs = policy.probabilities_batch(inputs)
        for i in range(77):
            lp, g = policy.log_prob_and_grad(inputs[i], actions[i])
            assert log_probs[i] == lp and grads[i].tobytes() == g.tobytes()
            assert probs[i].tobytes() == policy.probabilities(inputs[i]).tobytes()
    with pytest.raises(IndexError, match="action 5 \\(row 1\\) outside"):
        policy.grad_log_prob_batch(inputs[:2], np.array([0, 5]))


def test_gradient_matches_finite_differences():
    policy = pqrl.PqcPolicy("mountaincar-softmax", depth=4, init_seed=1)
    s, a = np.array([-0.3, 0.02]), 1
    grad = policy.grad_log_prob(s, a)
    base = policy.parameters
    eps = 1e-6
    for k in range(0, base.size, 5):
        up, down = base.copy(), base.copy()
        up[k] += eps
        down[k] -= eps
        policy.parameters = up
        lp_up = np.log(policy.probabilities(s)[a])
        policy.parameters = down
        lp_down = np.log(policy.probabilities(s)[a])
        assert abs((lp_up - lp_down) / (2 * eps) - grad[k]) < 1e-7
    policy.parameters = base


def test_sampling_is_seeded_and_follows_the_probabilities():
    policy = pqrl.PqcPolicy("cartpole-softmax", depth=1)
    s = np.array([0.1, 0.2, 0.3, 0.4])
    assert policy.sample(s, 5) == policy.sample(s, 5)
    rng = pqrl.Rng(9)
    draws = np.array([policy.sample(s, rng) for _ in range(4000)])
    p1 = policy.probabilities(s)[1]
    assert abs(draws.mean() - p1) < 4 * np.sqrt(p1 * (1 - p1) / 4000)
    gen = np.random.default_rng(1)
    draws = np.array([policy.sample(s, gen) for _ in range(4000)])
    assert abs(draws.mean() - p1) < 4 * np.sqrt(p1 * (1 - p1) / 4000)


def test_policies_pickle():
    import pickle

    policy = pqrl.PqcPolicy("cartpole-softmax", depth=5, init_seed=7)
    policy.beta = 2.5
    copy = pickle.loads(pickle.dumps(policy))
    s = np.array([0.1, 0.2, 0.3, 0.4])
    assert copy.beta == 2.5 and copy.probabilities(s).tobytes() == policy.probabilities(s).tobytes()


def test_torch_autograd_function_recipe():
    torch = pytest.importorskip("torch", reason="PyTorch is not installed")

    class PqcLogProb(torch.autograd.Function):
        # The recipe of python/README.md.
        @staticmethod
        def forward(ctx, params, inputs, actions, policy):
            policy.parameters = params.detach().numpy()
            log_probs, grads = policy.grad_log_prob_batch(inputs.numpy(), actions.numpy())
            ctx.save_for_backward(torch.from_numpy(grads))
            return torch.from_numpy(log_probs)

        @staticmethod
        def backward(ctx, grad_output):
            (grads,) = ctx.saved_tensors
            return grad_output @ grads, None, None, None

    policy = pqrl.PqcPolicy("cartpole-softmax", depth=1)
    params = torch.tensor(policy.parameters, requires_grad=True)
    inputs = torch.rand(8, 4, dtype=torch.float64)
    actions = torch.randint(0, 2, (8,))
    loss = PqcLogProb.apply(params, inputs, actions, policy).sum()
    loss.backward()
    _, grads = policy.grad_log_prob_batch(inputs.numpy(), actions.numpy())
    np.testing.assert_allclose(params.grad.numpy(), grads.sum(axis=0), atol=1e-12)


def _layered_model(qubits):
    return {
        "qubits": qubits,
        "depth": 2,
        "topology": "circular",
        "trainable_entanglement": True,
        "kind": "softmax",
        "observables": [[{"z": [0, 1], "weight": 0}], [{"z": [0, 1], "coefficient": -1, "weight": 0}]],
    }


def test_fused_simulator_equals_op_by_op_to_rounding_and_survives_pickling():
    import pickle

    model = _layered_model(9)
    exact = pqrl.PqcPolicy(model=model, init_seed=3)
    fused = pqrl.PqcPolicy(model=model, init_seed=3, simulator="fused")
    assert exact.simulator == "op-by-op" and fused.simulator == "fused"
    s = np.linspace(-1.0, 1.0, 9)
    assert np.max(np.abs(exact.probabilities(s) - fused.probabilities(s))) < 1e-12
    grad_e, grad_f = exact.grad_log_prob(s, 1), fused.grad_log_prob(s, 1)
    assert np.max(np.abs(grad_e)) > 1e-3
    assert np.max(np.abs(grad_e - grad_f)) < 1e-10
    copy = pickle.loads(pickle.dumps(fused))
    assert copy.simulator == "fused"
    assert copy.grad_log_prob(s, 1).tobytes() == grad_f.tobytes()
    fused.simulator = "op-by-op"
    assert fused.grad_log_prob(s, 1).tobytes() == grad_e.tobytes()
    with pytest.raises(ValueError, match="'euler' is not one of op-by-op, fused"):
        fused.simulator = "euler"
