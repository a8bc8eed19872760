#!/bin/bash
# side-by-side flapgym bench, alternating trees, pinned to core 1; args: out.jsonl rounds tree...
# usage: benchmarks/bench_side.sh OUT.jsonl ROUNDS TREE...   (first tree: the reference)
# then:  python benchmarks/bench_side_report.py OUT.jsonl
out=$1; rounds=$2; shift 2; : > $out
for tree in "$@"; do for gait in monarch-hover monarch-climb hawkmoth-hover; do
  (cd /tmp && PYTHONPATH=$tree NUMBA_NUM_THREADS=1 taskset -c 1 flapgym bench --gait $gait --repeats 1 --seconds 0.1 --batch 16 --json >/dev/null 2>&1); done; done
for round in $(seq $rounds); do
  for gait in monarch-hover monarch-climb hawkmoth-hover; do
    for tree in "$@"; do
      r=$(cd /tmp && PYTHONPATH=$tree NUMBA_NUM_THREADS=1 taskset -c 1 flapgym bench --gait $gait --repeats 5 --seconds 0.4 --batch 16 --json 2>/dev/null | python -c "import json,sys;print(json.dumps(json.load(sys.stdin)))")
      echo "{\"round\": $round, \"gait\": \"$gait\", \"tree\": \"$tree\", \"r\": $r}" >> $out
    done
  done
done
