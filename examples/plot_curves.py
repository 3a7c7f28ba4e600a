#!/usr/bin/python3
"""Plot learning curves of `pqrl train` runs like Fig. 3 of Jerbi et al. (2021).

Each --curves group is a label followed by the curve.csv files of several runs
(seeds); the plot shows the mean over the runs, per episode, with a band of ± one
standard deviation. Run with Debian's python (it has matplotlib):

  /usr/bin/python3 examples/plot_curves.py --out cartpole.png --title CartPole-v1 \
      --curves SOFTMAX-PQC runs/cp-softmax-*/curve.csv \
      --curves RAW-PQC runs/cp-raw-*/curve.csv

It also prints, per group, the number of runs and the mean ± std of the chosen
column at the last episode common to all runs.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_column(path, column):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"plot_curves.py: {path} has no episodes")
    if column not in rows[0]:
        raise SystemExit(f"plot_curves.py: {path} has no column '{column}' (columns: {', '.join(rows[0])})")
    return np.array([float(r[column]) for r in rows])


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--curves", nargs="+", action="append", required=True, metavar=("LABEL", "CSV"),
                        help="a label, then the curve.csv files of its runs")
    parser.add_argument("--out", required=True, help="PNG file to write")
    parser.add_argument("--column", default="mean_last_10",
                        help="curve.csv column to average (default mean_last_10; 'return' for raw returns)")
    parser.add_argument("--title", default="", help="plot title")
    parser.add_argument("--ylabel", default="Return (mean of last 10 episodes)")
    args = parser.parse_args(argv)

    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=120)
    for group in args.curves:
        if len(group) < 2:
            raise SystemExit(f"plot_curves.py: --curves {group[0]} lists no files")
        label, files = group[0], group[1:]
        curves = [read_column(f, args.column) for f in files]
        n = min(len(c) for c in curves)
        data = np.stack([c[:n] for c in curves])
        mean = data.mean(axis=0)
        std = data.std(axis=0)
        episodes = np.arange(1, n + 1)
        line, = ax.plot(episodes, mean, label=f"{label} ({len(files)} runs)")
        ax.fill_between(episodes, mean - std, mean + std, color=line.get_color(), alpha=0.25, linewidth=0)
        print(f"{label}: {len(files)} runs, episode {n}: {args.column} {mean[-1]:.2f} ± {std[-1]:.2f}")
    ax.set_xlabel("Episode")
    ax.set_ylabel(args.ylabel)
    if args.title:
        ax.set_title(args.title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out)


if __name__ == "__main__":
    main(sys.argv[1:])
