#!/bin/bash
# Scaling table of docs/performance.md: chuteflow bench at four grid sizes on 1 and 2 threads,
# three interleaved repetitions (this VM drifts by +-15 % over minutes; take the best of each).
# Usage: scripts/bench_scaling.sh [BINARY] > scaling.jsonl
B=${1:-target/release/chuteflow}
for rep in 1 2 3; do
  for g in "300 90 2000" "600 180 500" "1200 360 150" "2400 720 40"; do
    set -- $g
    for t in 1 2; do
      "$B" bench --cells-x "$1" --cells-y "$2" --threads "$t" --steps "$3" --json 2>/dev/null | tail -1
    done
  done
done
