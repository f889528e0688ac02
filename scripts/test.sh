#!/usr/bin/env bash
# README quick start, second command: set up, build, run the unit and regression tests.
#   scripts/test.sh             ./build (Release), as CI runs it
#   scripts/test.sh --sanitize  ./build-asan: AddressSanitizer + UndefinedBehaviorSanitizer (halt on the first
#                               finding), LeakSanitizer with scripts/sanitizers/lsan.supp (third-party leaks
#                               only); the same unit and regression tiers, several times slower
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [[ "${1:-}" == "--sanitize" ]]; then
    shift
    "$root/scripts/setup.sh"
    flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
    # Exported, so the projects the tests configure themselves (the install consumer) link the same runtime.
    export CFLAGS="$flags" CXXFLAGS="$flags" LDFLAGS="-fsanitize=address,undefined"
    cmake -S "$root" -B "$root/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DGRANVAL_BUILD_BENCHMARKS=OFF "$@" >/dev/null
    cmake --build "$root/build-asan" --parallel "$(nproc)"
    export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
    export LSAN_OPTIONS="suppressions=$root/scripts/sanitizers/lsan.supp:print_suppressions=0"
    cd "$root/build-asan"
    ctest -L 'unit|regression' --output-on-failure --parallel "$(nproc)" --timeout 1800
    exit
fi
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
cd "$root/build"
ctest -L 'unit|regression' --output-on-failure --parallel "$(nproc)" --timeout 900
