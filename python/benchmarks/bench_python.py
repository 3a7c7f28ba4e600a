"""Python-visible overhead of the pqrl package against the same work in C++.

1. CartPole stepping: a Python loop over env.step() against the C++ step of
   build/examples/bench_envs (step_env/CartPole, the same action pattern, resets included).
   Target: at most 1.5 µs per step above C++.
2. A batched SOFTMAX-PQC (CartPole, depth 5) evaluation of 1,000 inputs from Python
   (policy.probabilities_batch) against 1,000 × the C++ probabilities() of
   build/examples/bench_quantum (BM_PolicyProbabilities). Target: within 1.5×.

Run: PYTHONPATH=build/python python3 python/benchmarks/bench_python.py [--check]
Each figure is the median of several repetitions (the machine may be shared).
"""

import json
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

import pqrl

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cpp_ns(binary, benchmark_filter):
    path = ROOT / "build" / "examples" / binary
    if not path.exists():
        return None
    out = subprocess.run(
        [str(path), f"--benchmark_filter={benchmark_filter}", "--benchmark_format=json", "--benchmark_repetitions=5",
         "--benchmark_report_aggregates_only=true"],
        check=True, capture_output=True, text=True,
    ).stdout
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            return b["cpu_time"] * {"ns": 1, "us": 1e3, "ms": 1e6}[b["time_unit"]]
    return None


def python_step_ns(steps=200_000):
    env = pqrl.make("CartPole-v1")
    env.reset(seed=0)
    step, reset = env.step, env.reset
    actions = [(t * 2654435761 >> 7) % 2 for t in range(steps)]
    start = time.process_time_ns()
    for a in actions:
        _, _, terminated, truncated, _ = step(a)
        if terminated or truncated:
            reset()
    return (time.process_time_ns() - start) / steps


def python_batch_ns(n=1000, reps=20):
    policy = pqrl.PqcPolicy("cartpole-softmax", depth=5, init_seed=3)
    inputs = np.random.default_rng(0).uniform(-0.2, 0.2, (n, 4))
    times = []
    for _ in range(reps):
        start = time.process_time_ns()
        policy.probabilities_batch(inputs)
        times.append(time.process_time_ns() - start)
    return statistics.median(times)


def main():
    check = "--check" in sys.argv
    ok = True
    py_step = statistics.median(python_step_ns() for _ in range(5))
    c_step = cpp_ns("bench_envs", "step_env/CartPole$")
    print(f"CartPole step from Python: {py_step:.0f} ns")
    if c_step is not None:
        overhead = py_step - c_step
        print(f"CartPole step in C++ (bench_envs): {c_step:.0f} ns -> Python-visible overhead {overhead:.0f} ns (target <= 1500)")
        ok &= overhead <= 1500
    py_batch = python_batch_ns()
    c_one = cpp_ns("bench_quantum", "BM_PolicyProbabilities$")
    print(f"1,000 CartPole SOFTMAX-PQC probabilities from Python (batched): {py_batch / 1e3:.0f} µs")
    if c_one is not None:
        ratio = py_batch / (1000 * c_one)
        print(f"... in C++ (1,000 x bench_quantum BM_PolicyProbabilities): {c_one:.0f} ns each, {c_one:.0f} µs -> ratio {ratio:.2f} (target <= 1.5)")
        ok &= ratio <= 1.5
    if check and not ok:
        sys.exit(1)


if __name__ == "__main__":
    main()
