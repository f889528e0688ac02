#!/usr/bin/env bash
# Runs the four fuzz harnesses (tests/fuzz) under libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer.
#   scripts/fuzz.sh [RUNS] [HARNESS...]   RUNS executions per harness (default 100000); all four unless named
# Configures and builds ./build-fuzz with clang (GRANVAL_LIBFUZZER=ON, the whole tree instrumented with
# -fsanitize=fuzzer-no-link,address,undefined). Each harness starts from a scratch copy of its seed corpus
# (tests/fuzz/corpus/<harness>) and the inputs that once were findings (tests/fuzz/findings/<harness>); a
# crash, a leak, a timeout (20 s) or more than 2 GB of memory for one input is a finding, written as
# build-fuzz/findings/<harness>/crash-*, leak-*, timeout-* or oom-*. Prints one line per harness (executions,
# seconds, result) and exits 1 if any harness had a finding.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-100000}
shift || true
harnesses=("$@")
((${#harnesses[@]})) || harnesses=(case calibration profile_series set)
build=$root/build-fuzz
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DGRANVAL_LIBFUZZER=ON -DGRANVAL_BUILD_BENCHMARKS=OFF \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" >/dev/null || exit 1
cmake --build "$build" --parallel "$(nproc)" --target "${harnesses[@]/#/fuzz_}" || exit 1
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" # any undefined operation ends the run
export LSAN_OPTIONS="suppressions=$root/scripts/sanitizers/lsan.supp:print_suppressions=0"
# fuzz_profile_series writes an HDF5 file per input: in memory (tmpfs) where there is one, twice as fast.
[[ -d /dev/shm && -w /dev/shm ]] && export TMPDIR=/dev/shm
status=0
for h in "${harnesses[@]}"; do
    work=$build/findings/$h
    rm -rf "$work" && mkdir -p "$work/corpus"
    log=$work/fuzz.log
    seeds=("$root/tests/fuzz/corpus/$h")
    [[ -n $(ls -A "$root/tests/fuzz/findings/$h" 2>/dev/null) ]] && seeds+=("$root/tests/fuzz/findings/$h")
    start=$(date +%s)
    "$build/tests/fuzz/fuzz_$h" -runs="$runs" -seed=1 -timeout=20 -rss_limit_mb=2048 -max_len=8192 \
        -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "${seeds[@]}" >"$log" 2>&1
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    if ((rc == 0)); then
        echo "fuzz_$h: ${execs:-?} executions in $(($(date +%s) - start)) s, no finding"
    else
        status=1
        echo "fuzz_$h: FINDING after ${execs:-?} executions (exit $rc): $(ls "$work" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' | tr '\n' ' ')"
        grep -E "ERROR|runtime error|==[0-9]+==|#[0-9]+ " "$log" | head -n 20 | sed 's/^/    /'
    fi
done
exit $status
