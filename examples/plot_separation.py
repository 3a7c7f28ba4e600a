#!/usr/bin/env python3
"""Plot the separation experiment: value against bits, one line per agent, one panel per
environment, with the lemmas' bounds as bands.

Usage: /usr/bin/python3 examples/plot_separation.py RESULTS_DIR [--out FILE.png]

Reads RESULTS_DIR/results.json (written by `pqrl separation`); writes RESULTS_DIR/separation.png
unless --out says otherwise. Needs Debian's matplotlib (python3-matplotlib), hence /usr/bin/python3.
Bands: green from the quantum agents' promised value up to V_opt (Lemma 4: 0.98·F, Lemma 5:
V_opt − 0.1, Lemma 6: the value 1 needs P[V = 1] ≥ 0.98, drawn at 0.98); red from V_rand up to the
classical bound (Lemma 5: V_rand + 0.1; SL and Deterministic: the operational 0.1 margin standing
in for 1/poly(n)). Error bars are the 95% intervals of the summary rows.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TITLES = {
    "sl": "SL-DLP (Lemma 4)",
    "cliffwalk": "Cliffwalk-DLP (Lemma 5)",
    "deterministic": "Deterministic-DLP (Lemma 6)",
}
STYLE = {
    "quantum": dict(color="tab:green", marker="o", linewidth=2.5),
    "dlp-solver": dict(color="tab:purple", marker="s", linestyle="--"),
    "random": dict(color="tab:gray", marker="x"),
    "tabular": dict(color="tab:orange", marker="^"),
    "nearest-neighbour": dict(color="tab:brown", marker="v"),
    "linear": dict(color="tab:blue", marker="d"),
    "dnn": dict(color="tab:red", marker="P"),
}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results_dir")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    path = os.path.join(args.results_dir, "results.json")
    with open(path) as f:
        doc = json.load(f)
    config = doc["config"]
    rows = doc["summary"]
    envs = [e for e in config["envs"] if any(r["env"] == e for r in rows)]
    if not envs:
        print(f"plot_separation: no summary rows in {path}", file=sys.stderr)
        return 1
    fig, axes = plt.subplots(1, len(envs), figsize=(6 * len(envs), 4.8), squeeze=False)
    for ax, env in zip(axes[0], envs):
        env_rows = [r for r in rows if r["env"] == env]
        bits = sorted({r["bits"] for r in env_rows})
        v_rand = env_rows[0]["v_rand"]
        v_opt = env_rows[0]["v_opt"]
        quantum_bound, classical_bound = None, None
        for r in env_rows:
            for c in r["checks"]:
                if c["name"] == f"lemma{ {'sl': 4, 'cliffwalk': 5, 'deterministic': 6}[env] }.quantum":
                    quantum_bound = c["bound"]
                if c["name"].endswith(".classical"):
                    classical_bound = c["bound"]
        lo, hi = min(bits) / 1.15, max(bits) * 1.15
        if quantum_bound is not None:
            ax.axhspan(quantum_bound, v_opt, color="tab:green", alpha=0.12, label="quantum promise (lemma)")
        if classical_bound is not None:
            ax.axhspan(v_rand, classical_bound, color="tab:red", alpha=0.10, label="classical bound (lemma)")
        ax.axhline(v_rand, color="black", linestyle=":", linewidth=1, label="V_rand")
        ax.axhline(v_opt, color="black", linestyle="-.", linewidth=1, label="V_opt")
        for agent in config["agents"]:
            series = sorted((r for r in env_rows if r["agent"] == agent), key=lambda r: r["bits"])
            if not series:
                continue
            xs = [r["bits"] for r in series]
            ys = [r["value"]["mean"] for r in series]
            es = [r["value"]["half_width"] for r in series]
            ax.errorbar(xs, ys, yerr=es, capsize=3, label=agent, **STYLE.get(agent, {}))
        ax.set_xscale("log", base=2)
        ax.set_xticks(bits)
        ax.set_xticklabels([str(b) for b in bits])
        ax.set_xlim(lo, hi)
        ax.set_xlabel("bits of p (n)")
        ax.set_ylabel("V(s0)" if env != "deterministic" else "V(x0) = P[test state right]")
        ax.set_title(f"{TITLES[env]}, primes: {config['primes'][env]}")
        ax.grid(alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    seen = dict(zip(labels, handles))
    for ax in axes[0][1:]:
        h, l = ax.get_legend_handles_labels()
        for handle, label in zip(h, l):
            seen.setdefault(label, handle)
    fig.legend(list(seen.values()), list(seen.keys()), loc="lower center", ncol=min(6, len(seen)), fontsize=9)
    fig.suptitle(f"Quantum DLP agents vs classical baselines (master seed {config['master_seed']}, "
                 f"{config['seeds']} seeds per point)")
    fig.tight_layout(rect=(0, 0.12, 1, 0.95))
    out = args.out or os.path.join(args.results_dir, "separation.png")
    fig.savefig(out, dpi=120)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
