#!/usr/bin/python3
"""Summarise `pqrl train` runs named GROUP-sSEED (as examples/reproduce_rl.sh writes them).

  /usr/bin/python3 examples/summarize_runs.py RUNS_DIR

Prints a Markdown table, one row per group: the number of runs; the mean ± std over
runs of the mean return of the last 10 episodes at the end, and of the mean return
over the last 100 episodes; and, where a target is defined (CartPole 500, Acrobot
-100, Cliffwalk-PQC 20, CognitiveRadio 95), how many runs reached a mean of the last
10 episodes at or above it and the median of the first episode where they did.
"""
import csv
import os
import re
import statistics
import sys

TARGETS = {"cartpole": 500.0, "acrobot": -100.0, "cliffwalk-pqc": 20.0, "cognitive-radio": 95.0}


def target_for(group):
    for prefix, value in TARGETS.items():
        if group.startswith(prefix):
            return value
    return None


def fmt(values):
    if len(values) == 1:
        return f"{values[0]:.1f}"
    return f"{statistics.mean(values):.1f} ± {statistics.pstdev(values):.1f}"


def main(runs_dir):
    groups = {}
    for name in sorted(os.listdir(runs_dir)):
        m = re.fullmatch(r"(.+)-s(\d+)", name)
        path = os.path.join(runs_dir, name, "curve.csv")
        if m and os.path.isfile(path) and os.path.isfile(os.path.join(runs_dir, name, "params.json")):
            groups.setdefault(m.group(1), []).append(path)
    print("| group | runs | episodes | final mean of last 10 | mean return, last 100 episodes | mean length, last 100 | reached target (first episode, median) |")
    print("|---|---|---|---|---|---|---|")
    for group, paths in groups.items():
        finals, last100, lengths, firsts, episodes = [], [], [], [], set()
        for path in paths:
            with open(path, newline="") as f:
                rows = list(csv.DictReader(f))
            episodes.add(len(rows))
            finals.append(float(rows[-1]["mean_last_10"]))
            tail = [float(r["return"]) for r in rows[-100:]]
            last100.append(sum(tail) / len(tail))
            tail_lengths = [float(r["length"]) for r in rows[-100:]]
            lengths.append(sum(tail_lengths) / len(tail_lengths))
            t = target_for(group)
            if t is not None:
                hit = next((int(r["episode"]) for r in rows if float(r["mean_last_10"]) >= t), None)
                if hit is not None:
                    firsts.append(hit)
        t = target_for(group)
        reached = "–" if t is None else (
            f"{len(firsts)}/{len(paths)} ≥ {t:g}" + (f" (episode {statistics.median(firsts):g})" if firsts else ""))
        print(f"| {group} | {len(paths)} | {'/'.join(str(e) for e in sorted(episodes))} | {fmt(finals)} | {fmt(last100)} | {fmt(lengths)} | {reached} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    main(sys.argv[1])
