#!/usr/bin/env bash
# Regression: the default job, `granval validate` with no argument (data/validation/default.toml, the README's
# first command), run from the repository root with --strict, so a verdict other than "pass" against the
# default job's own tolerances (extraction error plus the coarse run's resolution error) fails the test.
# The report must carry the sentence of validation.note saying what the verdict measures.
# Usage: regression_default_job.sh GRANVAL SOURCE_DIR WORKDIR
set -euo pipefail
granval=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$src"
if ! "$granval" validate --strict --reports "$work/reports" > "$work/validate.out" 2> "$work/validate.err"; then
    cat "$work/validate.out" "$work/validate.err" >&2
    fail "the default job is not judged 'pass'"
fi
cat "$work/validate.out"
grep -q '^case dry_loose: pass$' "$work/validate.out" || fail "default job: no 'case dry_loose: pass' line"
[ "$(grep -cE '^  [a-z_]+ +.*\(tolerance .*\) +pass$' "$work/validate.out")" -eq 7 ] || fail "default job: not 7 judged scores passing"
report=$work/reports/dry_loose/index.html
[ -f "$report" ] || fail "default job: $report missing"
grep -q 'What the verdict measures:</strong>.*extraction error' "$report" ||
    fail "default job: the report does not say what its verdict measures"
grep -q 'The footage is synthetic' "$report" || fail "default job: the report does not say the footage is synthetic"
echo "default job regression: ok"
