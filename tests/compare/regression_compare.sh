#!/usr/bin/env bash
# Regression: `granval compare` and `granval report` through the real executable on generated profile files;
# exit codes and messages on bad input. Usage: regression_compare.sh GRANVAL MAKE_PROFILES WORKDIR
set -euo pipefail
granval=$1 make=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$make" exp.h5 experiment --flow -1 --gate 0.3
"$make" sim.h5 simulation --runout 0.0918
"$make" rep.h5 experiment --runout 0.0905
"$make" coarse.h5 simulation --runout 0.0936
cat > tol.toml <<'TOML'
[validation]
nrmse_h_max = 0.1
area_error_max = 0.1
one_minus_iou_max = 0.2
hausdorff_max = 0.2
runout_error_max = 0.05
final_height_error_max = 0.05
collapse_duration_error_max = 0.3
TOML

# A passing comparison, mirrored (the experiment flows towards -x), with a repeat and a second resolution.
"$granval" compare exp.h5 sim.h5 --out reports/dry --tolerances tol.toml --repeat rep.h5 \
    --dx 0.002 --resolution coarse.h5=0.004 --index reports --strict > compare.out
for f in reports/dry/index.html reports/dry/scores.json reports/dry/aligned.h5 reports/dry/timeseries.csv reports/index.html; do
    [ -s "$f" ] || fail "$f missing"
done
grep -q '"verdict": "pass"' reports/dry/scores.json || fail "verdict not pass"
grep -q '"mirrored": true' reports/dry/scores.json || fail "mirroring not reported"
grep -q '"quantity": "final_runout"' reports/dry/scores.json || fail "no V&V 20 entry"
grep -q '"metric": "nrmse_h"' reports/dry/scores.json || fail "no GCI entry"
grep -q 'data-figure="runout"' reports/dry/index.html || fail "runout figure missing"
grep -q 'href="dry/index.html"' reports/index.html || fail "index does not list the case"
grep -q '^case dry: pass' compare.out || fail "summary not printed"

# The duration threshold: one for both series, from the option, with the durations at half and twice it.
"$granval" compare exp.h5 sim.h5 --out reports/threshold --tolerances tol.toml --duration-threshold 0.02 > /dev/null
value() { # scores.json, key: the score's value
    grep -A1 "\"key\": \"$2\"," "$1" | sed -n 's/.*"value": \(.*\),$/\1/p'
}
t=reports/threshold/scores.json d=reports/dry/scores.json
[ "$(value $t collapse_duration_threshold)" = 0.02 ] || fail "--duration-threshold not applied"
[ "$(value $d collapse_duration_threshold)" = 0.01 ] || fail "default duration threshold is not 0.01"
[ "$(value $t collapse_duration_sim_at_half_threshold)" = "$(value $d collapse_duration_sim)" ] ||
    fail "duration at half of 0.02 differs from the duration at 0.01"
[ "$(value $d collapse_duration_sim_at_twice_threshold)" = "$(value $t collapse_duration_sim)" ] ||
    fail "duration at twice 0.01 differs from the duration at 0.02"
[ "$(value $t collapse_duration_sim)" != "$(value $d collapse_duration_sim)" ] ||
    fail "the threshold did not change the duration"

# The report is rebuilt from the folder alone.
rm reports/dry/index.html
"$granval" report reports/dry > /dev/null
[ -s reports/dry/index.html ] || fail "report did not rebuild index.html"
"$granval" report reports > /dev/null

# A failing tolerance: exit 0 by default, non-zero with --strict.
"$make" long.h5 simulation --runout 0.12
"$granval" compare exp.h5 long.h5 --out reports/long --tolerances tol.toml > /dev/null
grep -q '"verdict": "fail"' reports/long/scores.json || fail "long runout should fail"
if "$granval" compare exp.h5 long.h5 --out reports/long --tolerances tol.toml --strict > /dev/null 2>&1; then
    fail "--strict should exit non-zero on a failed tolerance"
fi

# Bad input: a clear message and a non-zero exit, and no report that looks complete.
expect_error() { # name, expected text, command...
    local name=$1 text=$2
    shift 2
    if "$@" > "$name.out" 2> "$name.err"; then fail "$name: exit 0"; fi
    grep -q -- "$text" "$name.err" || { cat "$name.err" >&2; fail "$name: message lacks '$text'"; }
    [ ! -e "bad/$name/index.html" ] || fail "$name: wrote a report"
}
"$make" v2.h5 simulation --schema-version 2
"$make" mm.h5 simulation --units mm
"$make" nogate.h5 simulation --drop-attribute gate_x
"$make" late.h5 simulation --start 10
printf '[validation]\nnrmse_h_max = 0.1\n' > partial.toml
expect_error version "schema_version is 2" "$granval" compare exp.h5 v2.h5 --out bad/version
expect_error units "'units' is 'mm'" "$granval" compare exp.h5 mm.h5 --out bad/units
expect_error attribute "'gate_x' is missing" "$granval" compare exp.h5 nogate.h5 --out bad/attribute
expect_error times "do not overlap" "$granval" compare exp.h5 late.h5 --out bad/times
expect_error tolerances "runout_error_max" "$granval" compare exp.h5 sim.h5 --out bad/tolerances --tolerances partial.toml
expect_error swapped "expected 'experiment'" "$granval" compare sim.h5 exp.h5 --out bad/swapped
expect_error threshold "expected a fraction of the column area" "$granval" compare exp.h5 sim.h5 --out bad/threshold --duration-threshold 0
expect_error missing "missing.h5" "$granval" compare exp.h5 missing.h5 --out bad/missing
echo "compare regression: ok"
