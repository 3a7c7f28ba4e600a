#!/bin/sh
# Runs the learning experiments reported in learners/rl/README.md, one run at a time
# on one core, and plots them (mean ± std over seeds, like Fig. 3 of the paper).
#   examples/reproduce_rl.sh BUILD_DIR OUT_DIR
# SEEDS (default "1 2 3 4 5 6 7 8 9 10") and ACROBOT_SEEDS (default: SEEDS; Acrobot is the slow one)
# choose the seeds; EPISODES (default 1000) the length of every run; SHOTS_SEEDS (default
# none) adds the finite-shot and noisy CartPole runs of issue 14.
set -eu
build=${1:?usage: reproduce_rl.sh BUILD_DIR OUT_DIR}
out=${2:?usage: reproduce_rl.sh BUILD_DIR OUT_DIR}
seeds=${SEEDS:-"1 2 3 4 5 6 7 8 9 10"}
acrobot_seeds=${ACROBOT_SEEDS:-$seeds}
episodes=${EPISODES:-1000}
pqrl="nice $build/examples/pqrl"
here=$(dirname "$0")
mkdir -p "$out"

run() {  # name seed args...
  name=$1; seed=$2; shift 2
  dir="$out/$name-s$seed"
  if [ ! -f "$dir/params.json" ]; then
    # A run stopped part-way is continued (pqrl train refuses to overwrite a folder holding a run).
    if [ -f "$dir/run.json" ] || [ -f "$dir/checkpoint.json" ]; then
      $pqrl train --resume "$dir" --quiet --json >"$dir.summary.json"
    else
      $pqrl train "$@" --episodes "$episodes" --seed "$seed" --out "$dir" --quiet --json >"$dir.summary.json"
    fi
  fi
  echo "$name seed $seed: $(cat "$dir.summary.json" 2>/dev/null)"
}

for s in $seeds; do
  run cartpole-softmax "$s" --env CartPole-v1 --model softmax
  run cartpole-raw "$s" --env CartPole-v1 --model raw
  run cartpole-softmax-depth1 "$s" --env CartPole-v1 --model softmax --depth 1
  run cartpole-raw-depth1 "$s" --env CartPole-v1 --model raw --depth 1
  run cartpole-dnn "$s" --env CartPole-v1 --model dnn
  run mountaincar-softmax "$s" --env MountainCar-v0 --model softmax
  run mountaincar-raw "$s" --env MountainCar-v0 --model raw
  run sl-pqc-softmax "$s" --env SL-PQC --model softmax
  run sl-pqc-dnn "$s" --env SL-PQC --model dnn
  run cliffwalk-pqc-softmax "$s" --env Cliffwalk-PQC --model softmax
  run cliffwalk-pqc-dnn "$s" --env Cliffwalk-PQC --model dnn
  for e in 1 2; do  # two more generating PQCs
    run sl-pqc-env$e-softmax "$s" --env SL-PQC --pqc-seed "$e" --model softmax
    run sl-pqc-env$e-dnn "$s" --env SL-PQC --pqc-seed "$e" --model dnn
    run cliffwalk-pqc-env$e-softmax "$s" --env Cliffwalk-PQC --pqc-seed "$e" --model softmax
    run cliffwalk-pqc-env$e-dnn "$s" --env Cliffwalk-PQC --pqc-seed "$e" --model dnn
  done
  run cartpole-softmax-standardized "$s" --env CartPole-v1 --model softmax --standardize-returns
  for n in 2 3 4 5; do
    run cognitive-radio-n$n "$s" --env CognitiveRadio --qubits "$n" --model softmax
  done
done
for s in $acrobot_seeds; do
  run acrobot-softmax "$s" --env Acrobot-v1 --model softmax
  run acrobot-raw "$s" --env Acrobot-v1 --model raw
done
# Issue 14: CartPole from 1,000 shots per circuit and under depolarizing noise (237
# circuits per step: about 200 times the exact run's CPU), for the seeds in SHOTS_SEEDS
# only (default: none) and SHOTS_EPISODES episodes (default 200).
for s in ${SHOTS_SEEDS:-}; do
  episodes_before=$episodes; episodes=${SHOTS_EPISODES:-200}
  run cartpole-softmax-shots1000 "$s" --env CartPole-v1 --model softmax --shots 1000
  run cartpole-softmax-depolarizing "$s" --env CartPole-v1 --model softmax \
    --noise depolarizing:0.01 --trajectories 10
  episodes=$episodes_before
done

plot() {  # png title label name [label name ...]
  png=$1; title=$2; shift 2
  set -- "$@"
  args=""
  while [ $# -gt 0 ]; do
    args="$args --curves $1 $(ls "$out"/"$2"-s*/curve.csv | tr '\n' ' ')"
    shift 2
  done
  # shellcheck disable=SC2086
  /usr/bin/python3 "$here/plot_curves.py" --out "$out/$png" --title "$title" $args
}
plot cartpole.png CartPole-v1 SOFTMAX-PQC cartpole-softmax RAW-PQC cartpole-raw
plot cartpole-depth1.png "CartPole-v1, depth 1 and DNN" SOFTMAX-PQC cartpole-softmax-depth1 RAW-PQC cartpole-raw-depth1 DNN cartpole-dnn
plot mountaincar.png MountainCar-v0 SOFTMAX-PQC mountaincar-softmax RAW-PQC mountaincar-raw
plot acrobot.png Acrobot-v1 SOFTMAX-PQC acrobot-softmax RAW-PQC acrobot-raw
plot sl-pqc.png SL-PQC SOFTMAX-PQC sl-pqc-softmax DNN sl-pqc-dnn
plot cliffwalk-pqc.png Cliffwalk-PQC SOFTMAX-PQC cliffwalk-pqc-softmax DNN cliffwalk-pqc-dnn
for e in 1 2; do
  plot sl-pqc-env$e.png "SL-PQC (--pqc-seed $e)" SOFTMAX-PQC sl-pqc-env$e-softmax DNN sl-pqc-env$e-dnn
  plot cliffwalk-pqc-env$e.png "Cliffwalk-PQC (--pqc-seed $e)" SOFTMAX-PQC cliffwalk-pqc-env$e-softmax DNN cliffwalk-pqc-env$e-dnn
done
plot cognitive-radio.png CognitiveRadio n=2 cognitive-radio-n2 n=3 cognitive-radio-n3 n=4 cognitive-radio-n4 n=5 cognitive-radio-n5
