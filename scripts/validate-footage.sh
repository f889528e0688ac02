#!/usr/bin/env bash
# Extraction from laboratory footage (docs/validation.md, "Extraction from footage"): extracts every moist
# (W1-W5) 1080p MP4 clip of a local mirror of nawafalfa/final-year-project with `granval extract` and scores
# the final deposit against the hand measurements of the repository's spreadsheet: the height H at the back
# wall and the deposit length L (back wall to where h falls below 1.5 cm), median relative errors, and the
# count of clips that extract. The dry W0 clips are never read (kept for an independent check).
#
# Usage: scripts/validate-footage.sh MIRROR_GIT_DIR CAL_DIR [SCRATCH] [-- extra `granval extract` args]
#   MIRROR_GIT_DIR  the mirror's git directory (no work tree needed)
#   CAL_DIR         one CAL file per clip, named <clip>.toml (e.g. D6_W1_R21.toml): scale and floor line read
#                   from the clip's first frame, tank.grain_diameter, tank.column_height
#   SCRATCH         folder for clips and profiles (default: a new folder under ${TMPDIR:-/tmp}); nothing is
#                   written elsewhere
# CLIP_FILTER (environment): an extended regular expression; only clips whose name matches are extracted.
# The footage has no licence: keep the clips, CAL files and per-clip numbers out of the repository.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
granval=${GRANVAL:-$root/build/apps/granval}
[[ $# -ge 2 ]] || { sed -n '2,16p' "$0"; exit 2; }
mirror=$1 cals=$2
shift 2
scratch=""
if [[ $# -gt 0 && $1 != -- ]]; then scratch=$1; shift; fi
[[ ${1:-} == -- ]] && shift
extra=("$@")
[[ -n $scratch ]] || scratch=$(mktemp -d "${TMPDIR:-/tmp}/validate-footage.XXXXXX")
mkdir -p "$scratch"
git --git-dir="$mirror" rev-parse --verify HEAD >/dev/null 2>&1 ||
    { echo "validate-footage: '$mirror' is not a git directory" >&2; exit 2; }
[[ -x $granval ]] || { echo "validate-footage: $granval not built (scripts/build.sh)" >&2; exit 2; }

sheet=$scratch/spreadsheet.xlsx
git --git-dir="$mirror" show "HEAD:data sudut,panjang,tinggi,waktu.xlsx" >"$sheet"
results=$scratch/results.csv
echo "clip,status,seconds" >"$results"
mapfile -t clips < <(git --git-dir="$mirror" ls-tree -r --name-only HEAD |
    grep -E '/Video Edit/D[0-9]+_W[1-5]_R[0-9]+\.mp4$' | grep -E -- "${CLIP_FILTER:-.}" | sort)
for path in "${clips[@]}"; do
    name=$(basename "$path" .mp4)
    cal=$cals/$name.toml
    if [[ ! -f $cal ]]; then
        echo "$name,no CAL,0" >>"$results"
        continue
    fi
    clip=$scratch/$name.mp4
    git --git-dir="$mirror" show "HEAD:$path" >"$clip"
    start=$(date +%s.%N)
    if "$granval" extract "$clip" --calibration "$cal" --out "$scratch/$name.h5" --csv "$scratch/$name.csv" \
        "${extra[@]}" >"$scratch/$name.log" 2>&1; then
        status=ok
    else
        status=failed
    fi
    echo "$name,$status,$(echo "$(date +%s.%N) - $start" | bc)" >>"$results"
    rm -f "$clip"
done

python3 - "$scratch" "$sheet" "$results" <<'EOF'
import csv, math, re, statistics, sys, zipfile
import xml.etree.ElementTree as ET
scratch, sheet, results = sys.argv[1:4]
ns = {'m': 'http://schemas.openxmlformats.org/spreadsheetml/2006/main'}
z = zipfile.ZipFile(sheet)
strings = [''.join(t.text or '' for t in si.iter('{%s}t' % ns['m']))
           for si in ET.fromstring(z.read('xl/sharedStrings.xml')).findall('m:si', ns)]
rels = {r.get('Id'): r.get('Target') for r in ET.fromstring(z.read('xl/_rels/workbook.xml.rels'))}
sheets = {s.get('name'): 'xl/' + rels[s.get('{http://schemas.openxmlformats.org/officeDocument/2006/relationships}id')]
          for s in ET.fromstring(z.read('xl/workbook.xml')).find('m:sheets', ns)}
def table(name):  # {(diameter mm, moisture column 0..5): [repeat values, cm]}
    out = {}
    for row in ET.fromstring(z.read(sheets[name])).iter('{%s}row' % ns['m']):
        cells = {}
        for c in row.findall('m:c', ns):
            v = c.find('m:v', ns)
            if v is None: continue
            cells[re.sub(r'\d', '', c.get('r'))] = strings[int(v.text)] if c.get('t') == 's' else v.text
        try: d = int(float(cells.get('A', '')))
        except ValueError: continue
        for k, col in enumerate('BCDEFG'):
            vals = [float(x) for x in re.findall(r'\d+(?:\.\d+)?', cells.get(col, ''))]
            if vals: out[(d, k)] = vals
    return out
L_table, H_table = table('L (Panjang)'), table('H (Tinggi)')

def final_profile(path):
    rows = [r for r in csv.reader(l for l in open(path) if not l.startswith('#'))][1:]
    frames = {}
    for t, x, h, *_ in rows:
        frames.setdefault(float(t), []).append((float(x), float(h)))
    times = sorted(frames)[-3:]  # median over the last three frames
    xs = [x for x, _ in frames[times[-1]]]
    hs = []
    for i in range(len(xs)):
        v = [frames[t][i][1] for t in times if not math.isnan(frames[t][i][1])]
        hs.append(statistics.median(v) if v else float('nan'))
    return xs, hs

errs_h, errs_l, ok, total, rows_out = [], [], 0, 0, []
for rec in csv.DictReader(open(results)):
    total += 1
    m = re.match(r'D(\d+)_W(\d)_R(\d)', rec['clip'])
    d, w, rep = int(m.group(1)), int(m.group(2)), int(m.group(3))
    if rec['status'] != 'ok':
        rows_out.append((rec['clip'], rec['status'], '', '', '', ''))
        continue
    ok += 1
    xs, hs = final_profile(f"{scratch}/{rec['clip']}.csv")
    order = sorted(range(len(xs)), key=lambda i: -xs[i])  # from the back wall (largest x) downstream
    bead = d / 1000.0
    wall = [hs[i] for i in order if xs[order[0]] - xs[i] <= bead and not math.isnan(hs[i])]
    H = statistics.median(wall) if wall else float('nan')
    # length: back wall to where h falls below 1.5 cm, gaps shorter than two beads ignored
    end, last_ok = xs[order[0]], xs[order[0]]
    for i in order:
        if math.isnan(hs[i]): continue
        if hs[i] >= 0.015: last_ok = xs[i]
        elif last_ok - xs[i] > 2 * bead: break
    L = abs(last_ok)
    H_ref = H_table[(d, w)][rep - 1] / 100
    L_ref = L_table[(d, w)][rep - 1] / 100
    eh, el = abs(H - H_ref) / H_ref, abs(L - L_ref) / L_ref
    errs_h.append(eh); errs_l.append(el)
    rows_out.append((rec['clip'], 'ok', f'{H*100:.2f}', f'{H_ref*100:.2f}', f'{L*100:.2f}', f'{L_ref*100:.2f}'))
with open(f'{scratch}/scores.csv', 'w') as f:
    f.write('clip,status,H_cm,H_ref_cm,L_cm,L_ref_cm\n')
    for r in rows_out: f.write(','.join(r) + '\n')
print(f'clips: {total}, extracted: {ok}')
if errs_h:
    def q(v, p): v = sorted(v); return v[min(len(v) - 1, int(p * len(v)))]
    print(f'final height at the back wall: median error {100*statistics.median(errs_h):.1f} % '
          f'(90th percentile {100*q(errs_h, 0.9):.1f} %)')
    print(f'deposit length (h >= 1.5 cm): median error {100*statistics.median(errs_l):.1f} % '
          f'(90th percentile {100*q(errs_l, 0.9):.1f} %)')
print(f'per-clip scores (not for the repository): {scratch}/scores.csv')
EOF
