#!/usr/bin/env bash
# Regenerates the bundled footage sample data/footage/synthetic_dry_loose/ (README.md there): the model's own
# dry loose run (data/cases/dry_loose.toml) simulated at a fine dx, drawn as bead-level footage by
# `granval render --grains`. The clip, its CAL.toml and truth.h5 are committed as data; this script is how
# they were made. Deterministic given the binary (the render's seed is fixed).
# Usage: scripts/make-sample.sh [WORKDIR]   (after scripts/build.sh; DX=0.002 by default, ~5 min on 2 cores)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
granval=${GRANVAL:-$root/build/apps/granval}
work=${1:-$root/out/make-sample}
dx=${DX:-0.002}
out=$root/data/footage/synthetic_dry_loose
mkdir -p "$work"
"$granval" simulate "$root/data/cases/dry_loose.toml" --out "$work/fine" --dx "$dx" --end-time 0.62 \
    --set output.particles=false --quiet
rm -rf "$work/render"
# 640 x 400 px at 250 fps (0.49 mm per px), 8 px beads (3.9 mm), 0.6 s of the collapse after 12 still frames.
"$granval" render "$work/fine/profiles.h5" --grains 8 --width 640 --height 400 --fps 250 --duration 0.6 \
    --codec h264 --name synthetic_dry_loose --out "$work/render"
mkdir -p "$out"
for f in synthetic_dry_loose.mp4 CAL.toml truth.h5; do
    cp "$work/render/$f" "$out/$f"
done
ls -l "$out"
