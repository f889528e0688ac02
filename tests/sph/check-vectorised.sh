#!/usr/bin/env bash
# Asserts that GCC vectorised every `#pragma omp simd` loop of the headers under ROOT, from the reports that
# -fopt-info-vec-optimized-missed wrote (tests/sph/CMakeLists.txt). A loop the compiler leaves scalar still gives
# right answers, 2-4x slower, and nothing else would notice: -ftrapping-math did that to every pair loop on
# AVX2 machines (docs/benchmarks.md, 2026-12-17).
# usage: check-vectorised.sh ROOT REPORT...
set -euo pipefail
root=$1
shift
for report in "$@"; do
    [[ -r $report ]] || { echo "check-vectorised: cannot read the vectorisation report $report" >&2; exit 2; }
done
loops=0
missed=0
while IFS=: read -r file line _; do
    rel=${file#"$root"/}
    loops=$((loops + 1))
    # GCC names a loop by its pragma, its `for` line or the first statement of its body.
    at="/${rel//./\\.}:($line|$((line + 1))|$((line + 2))):[0-9]+:"
    if ! grep -qE "$at optimized: loop vectorized" "$@"; then
        echo "NOT VECTORISED: $rel:$((line + 1)) (the loop after the omp simd of line $line)" >&2
        missed=$((missed + 1))
    elif grep -qE "$at missed: couldn't vectorize loop" "$@" &&
        ! sed -n "$((line - 1))p" "$file" | grep -q 'check-vectorised:'; then
        # some instantiations vectorised, others not; a loop may allow that by a comment line
        # "check-vectorised: ..." just above its pragma, saying which instantiation stays scalar and why
        echo "NOT VECTORISED in some instantiations: $rel:$((line + 1)) (omp simd of line $line)" >&2
        missed=$((missed + 1))
    fi
done < <(grep -rn --include='*.hpp' '#pragma omp simd' "$root")
if ((loops == 0)); then
    echo "check-vectorised: no '#pragma omp simd' found under $root" >&2
    exit 2
fi
echo "check-vectorised: $((loops - missed)) of $loops omp simd loops vectorised"
((missed == 0))
