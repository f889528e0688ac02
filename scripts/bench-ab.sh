#!/usr/bin/env bash
# Interleaved A/B of benchmark binaries on a machine whose speed drifts: runs each binary in turn REPS
# times with the same arguments and prints, per binary, its particle-steps/s figures sorted (compare the
# medians). Copy the "before" binary aside first, e.g. cp build/bench/bench_two_fluid /tmp/before.
# usage: scripts/bench-ab.sh REPS "ARGS" BINARY...
#   scripts/bench-ab.sh 5 "data/cases/water_loose.toml 0.00125 2 300 sph.precision=float" \
#       /tmp/before build/bench/bench_two_fluid
set -euo pipefail
reps=$1
args=$2
shift 2
declare -A figures
for ((r = 0; r < reps; ++r)); do
    for b in "$@"; do
        # shellcheck disable=SC2086 # ARGS is a word list
        v=$("$b" $args 2>&1 | tail -1 | grep -o '[0-9.e+]* particle-steps/s' | cut -d' ' -f1)
        figures[$b]="${figures[$b]:-} ${v:-failed}"
    done
done
for b in "$@"; do
    echo "$b: $(tr ' ' '\n' <<<"${figures[$b]}" | sed '/^$/d' | sort -g | tr '\n' ' ')"
done
