#!/usr/bin/env bash
# The docs check must be able to fail: it is run on small trees, one clean and the others with one planted
# problem each, and must pass the clean one and name the problem in each of the others.
#   tests/docs/check_docs_selftest.sh CHECK_SCRIPT SCRATCH_DIR
set -uo pipefail
check=${1:?usage: check_docs_selftest.sh CHECK_SCRIPT SCRATCH_DIR}
scratch=${2:?usage: check_docs_selftest.sh CHECK_SCRIPT SCRATCH_DIR}
rm -rf "$scratch" && mkdir -p "$scratch" || exit 2
failures=0

# A clean tree: README links a docs page, its heading and an image; CHANGELOG names dates only.
clean_tree() {
    local t=$1
    mkdir -p "$t/docs/img"
    printf '# tool\n\nSee [the checks](docs/checks.md#the-dam-break-1952) and ![a report](docs/img/r.png).\n' >"$t/README.md"
    printf '# Checks\n\n## The dam break (1952)\n\nBack to [the README](../README.md), [here](#checks).\n' >"$t/docs/checks.md"
    printf '# Changelog\n\n## 2026-12-20\n\n- The checks moved to [docs](docs/checks.md).\n' >"$t/CHANGELOG.md"
    : >"$t/docs/img/r.png"
}

expect_pass() {
    local name=$1 t="$scratch/$1"
    if ! out=$(bash "$check" "$t" 2>&1); then
        echo "FAIL: $name: the check rejected a clean tree: $out"
        failures=$((failures + 1))
    fi
}

# expect_fail NAME FILE TEXT MESSAGE: append TEXT to FILE of a clean tree; the check must fail naming MESSAGE.
expect_fail() {
    local name=$1 file=$2 text=$3 message=$4 t="$scratch/$1"
    clean_tree "$t"
    printf '%s\n' "$text" >>"$t/$file"
    out=$(bash "$check" "$t" 2>&1)
    local code=$?
    if [ "$code" -ne 1 ] || ! grep -qF -- "$message" <<<"$out"; then
        echo "FAIL: $name: expected exit 1 and '$message', got exit $code: $out"
        failures=$((failures + 1))
    fi
}

clean_tree "$scratch/clean"
expect_pass clean

s="Sess""ion" # kept apart so that this file itself holds no work-log reference
expect_fail session_heading docs/checks.md "## $s 18 (2026-12-18)" "work-log reference"
expect_fail session_lower README.md "As found in ${s,,} 6, the floor slides." "work-log reference"
expect_fail this_session README.md "Measured in this ${s,,} on two cores." "work-log reference"
expect_fail parenthesised CHANGELOG.md "- The gate (${s,,} 14) lifts." "work-log reference"
expect_fail whoever docs/checks.md "Estimates, for who""ever plans the next step." "work-log reference"
expect_fail clock_range docs/checks.md "Runs of 2026-12-18 21:54-00:50 U""TC." "work-log reference"
expect_fail first_person README.md "Here w""e think the lag is real." "work-log reference"
expect_fail outside_file docs/checks.md "The authors' layout (MODEL"".md sec. 4)." "work-log reference"
expect_fail dead_link README.md "See [formats](docs/formats.md)." "dead link"
expect_fail dead_image docs/checks.md "![plot](img/missing.png)" "dead link"
expect_fail dead_anchor README.md "See [a check](docs/checks.md#no-such-check)." "no heading with the anchor"
expect_fail dead_changelog_link CHANGELOG.md "- See [the report](reports/index.html)." "dead link"

if [ "$failures" -gt 0 ]; then
    echo "check_docs_selftest: $failures case(s) wrong"
    exit 1
fi
echo "check_docs_selftest: the clean tree passes, all 12 planted problems are caught"
