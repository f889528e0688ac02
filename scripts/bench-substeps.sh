#!/usr/bin/env bash
# The two-fluid step with the soil in lockstep (sph.soil_substeps=1) and sub-stepped (0, automatic), one
# binary, interleaved REPS times per configuration: prints the wall time per simulated second of each, sorted
# (compare the medians; docs/benchmarks.md). Particle-steps/s are not comparable across the two:
# a sub-stepped step covers about 3x the time.
# usage: scripts/bench-substeps.sh [REPS] [DX]      (defaults 5, the paper's 0.00125 m)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bench="$root/build/bench/bench_two_fluid"
[ -x "$bench" ] || "$root/scripts/build.sh" >/dev/null
reps=${1:-5}
dx=${2:-0.00125}
for cfg in "water_loose 2 float" "water_dense 2 float" "water_loose 1 float" "water_loose 2 double"; do
    read -r case threads precision <<<"$cfg"
    declare -A wall=()
    for ((k = 0; k < reps; ++k)); do
        for s in 1 0; do
            steps=$([ "$s" = 1 ] && echo 300 || echo 100)
            line=$("$bench" "$root/data/cases/$case.toml" "$dx" "$threads" "$steps" "sph.precision=$precision" \
                "sph.soil_substeps=$s" | tail -1)
            wall[$s]="${wall[$s]:-} $(grep -o '[0-9]* s of wall time' <<<"$line" | cut -d' ' -f1)"
            [ "$s" = 0 ] && n=$(grep -o 'sub-steps [0-9]*' <<<"$line" | cut -d' ' -f2)
        done
    done
    sorted() { tr ' ' '\n' <<<"$1" | sed '/^$/d' | sort -g | tr '\n' ' '; }
    echo "$case, $threads threads, $precision: lockstep $(sorted "${wall[1]}")| sub-stepped (n = $n) $(sorted "${wall[0]}")(s of wall time per simulated second)"
    unset wall
done
