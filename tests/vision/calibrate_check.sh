#!/usr/bin/env bash
# calibrate_check.sh GRANVAL CHECKER WORKDIR: `granval calibrate` from clicked points (the ruler ticks and
# floor line of a rendered clip, rounded to 0.1 px as a person would give them) writes a CAL.toml with which
# the clip extracts to its truth; degenerate points are refused.
set -euo pipefail
granval=$1 checker=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$granval" render --analytic dry --duration 0.3 --out "$work/footage" >/dev/null
# 400 px over 0.27 m from x = -0.01: u(x) = (x + 0.01) * 400 / 0.27 - 0.5; floor row 270.
"$granval" calibrate --ruler 88.4,270 --ruler 236.5,270 --ruler 384.7,270 --spacing 0.1 \
    --floor 88.4,270 --floor 384.7,270 --origin-x 0.05 --gate-x 0.06 --roi 0.0007,0.2579,0.106 \
    --mask 4,4,176,22 --fps 100 --check "$work/footage/clip.avi" --out "$work/CAL.toml" | tee "$work/calibrate.txt"
grep -q "reprojection RMS" "$work/calibrate.txt"
"$granval" extract "$work/footage/clip.avi" --calibration "$work/CAL.toml" --out "$work/profiles.h5"
"$checker" "$work/footage/truth.h5" "$work/profiles.h5" 0.5 1.0 1.0
if "$granval" calibrate --image-point 0,0 --tank-point 0,0 --image-point 10,0 --tank-point 0.1,0 \
    --image-point 20,0 --tank-point 0.2,0 --image-point 0,10 --tank-point 0,0.1 --gate-x 0.06 \
    --out "$work/bad.toml" 2>"$work/err.txt"; then
    echo "FAIL: collinear homography points accepted"; exit 1
fi
grep -q "collinear" "$work/err.txt"
# The bead diameter and column height land in [tank] and select the learned segmentation.
"$granval" calibrate --ruler 88.4,270 --ruler 384.7,270 --spacing 0.2 --floor 88.4,270 --floor 384.7,270 \
    --origin-x 0.05 --gate-x 0.06 --roi 0.0007,0.2579,0.106 --grain-diameter 0.004 --column-height 0.05 \
    --out "$work/beads.toml" >/dev/null
grep -q "^grain_diameter = 0.004" "$work/beads.toml"
grep -q "^column_height = 0.05" "$work/beads.toml"
# A lens known from elsewhere lands in [lens]; clicked points are undistorted through it.
"$granval" calibrate --ruler 88.4,270 --ruler 384.7,270 --spacing 0.2 --floor 88.4,270 --floor 384.7,270 \
    --origin-x 0.05 --gate-x 0.06 --camera 400,400,199.5,149.5 --distortion -0.1,0,0,0,0 \
    --out "$work/lens.toml" >/dev/null
grep -q "^camera = \[400.0*, 400.0*, 199.5, 149.5\]" "$work/lens.toml"
grep -q "^distortion = \[-0.1, 0.0*, 0.0*, 0.0*, 0.0*\]" "$work/lens.toml"
if "$granval" calibrate --ruler 88.4,270 --ruler 384.7,270 --floor 88.4,270 --floor 384.7,270 --gate-x 0.06 \
    --camera 400,400,199.5,149.5 --out "$work/half.toml" 2>"$work/err.txt"; then
    echo "FAIL: --camera without --distortion accepted"; exit 1
fi
grep -q "needs both --camera" "$work/err.txt"
# --check CAL.toml clip draws the calibration on the first frame.
"$granval" calibrate --check "$work/CAL.toml" "$work/footage/clip.avi" --out "$work/check.png"
test -s "$work/check.png"
test ! -e "$work/check.png.partial.png"
