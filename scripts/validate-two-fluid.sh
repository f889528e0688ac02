#!/usr/bin/env bash
# Validation runs of the submerged collapse (docs/validation.md "Submerged collapse"): the paper's water and
# glycerine cases, the column at rest, K3 = 0 and a lower k, at a coarse resolution, then one summary table.
#   scripts/validate-two-fluid.sh [OUT_DIR] [DX] [E]      (defaults: /tmp/granval-two-fluid, 0.005 m, the case
#                                                          files' E, Table I's 150 MPa)
# Two runs at a time, one thread each; about 40 min in all on 2 cores at the defaults since the soil sub-steps
# (90 min with the soil in lockstep). E = 15e6 saves the soil's sub-steps but has a 3.2x smaller numerical
# dissipation alpha c h than Table I's (docs/validation.md). A run whose
# OUT_DIR/NAME/run.json exists is not repeated (delete that folder to rerun it).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
exe="$root/build/apps/granval"
[ -x "$exe" ] || "$root/scripts/build.sh" >/dev/null
out=${1:-/tmp/granval-two-fluid}
dx=${2:-0.005}
E=${3:-}
mkdir -p "$out"
common="--dx $dx --quiet --set sph.threads=1 --set output.interval=0.02${E:+ --set soil.youngs_modulus=$E}"
run() { # name case end [extra --set ...]
  local name=$1 case=$2 end=$3; shift 3
  [ -f "$out/$name/run.json" ] && return 0
  "$exe" simulate "$root/data/cases/$case.toml" --out "$out/$name" $common --end-time "$end" "$@" \
    > "$out/$name.log" 2>&1 || echo "$name: failed (see $out/$name.log)"
}
run water_dense_at_rest water_dense_at_rest 0.5 & run water_loose water_loose 3.0 & wait
run water_dense water_dense 8.0 & run water_loose_k3_0 water_loose 3.0 --set soil.k3=0 & wait
run water_dense_k3_0 water_dense 4.5 --set soil.k3=0 & run water_loose_k_low water_loose 3.0 --set fluid.hydraulic_conductivity=1e-4 & wait
run glycerine_loose glycerine_loose 3.0 & run glycerine_dense glycerine_dense 3.0 & wait
python3 - "$out" <<'PY'
import csv, json, math, os, sys
out = sys.argv[1]
print("| run | status | duration (s) | runout (L-L0)/L0 | H/L0 | excess pore pressure 0-0.3 s mean (Pa) | phi_l t=0 -> end | max grain speed (m/s) | wall (s) |")
print("|---|---|---|---|---|---|---|---|---|")
for name in sorted(os.listdir(out)):
    d = os.path.join(out, name)
    if not os.path.isfile(os.path.join(d, "run.json")):
        continue
    js = json.load(open(os.path.join(d, "run.json")))
    rows = list(csv.DictReader(open(os.path.join(d, "diagnostics.csv"))))
    early = [float(r["excess_pore_pressure_mean"]) for r in rows if 0 < float(r["t"]) <= 0.3 + 1e-9]
    pe = sum(early) / len(early) if early else float("nan")
    vmax = max(float(r["max_speed"]) for r in rows)
    fmt = lambda v: "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else ("%.3g" % v)
    print("| %s | %s (t = %.2f s) | %s | %s | %s | %+.0f | %.4f -> %.4f | %.2g | %.0f |" % (
        name, js["status"], js["time"], fmt(js["collapse_duration"]), fmt(js["runout"]), fmt(js["final_height"]), pe,
        float(rows[0]["water_fraction_mean"]), float(rows[-1]["water_fraction_mean"]), vmax, js["wall_time"]))
PY
