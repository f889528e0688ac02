#!/usr/bin/env bash
# bad_input.sh GRANVAL WORKDIR: the bad inputs of issue 5 through the real executable. Each must fail with
# a message naming the file (exit 2), except a truncated clip, which keeps what was extracted (exit 0).
set -uo pipefail
granval=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
fail=0
expect() { # expect EXIT PATTERN -- command...
    local want=$1 pattern=$2
    shift 3
    "$@" >"$work/out.txt" 2>&1
    local rc=$?
    if [[ $rc -ne $want ]] || ! grep -q -- "$pattern" "$work/out.txt"; then
        echo "FAIL (exit $rc, wanted $want and /$pattern/): $*"; cat "$work/out.txt"; fail=1
    else
        echo "ok: $pattern"
    fi
}
"$granval" render --analytic dry --duration 0.2 --out "$work/ok" >/dev/null || exit 1
cal=$work/ok/CAL.toml
expect 2 "missing.avi' does not exist" -- "$granval" extract "$work/missing.avi" --calibration "$cal" --out "$work/x.h5"
head -c 20000 /dev/urandom >"$work/noise.mp4"
expect 2 "noise.mp4" -- "$granval" extract "$work/noise.mp4" --calibration "$cal" --out "$work/x.h5"
# Opened with the FFmpeg backend only: no other backend's assertion before granval's message.
if grep -qi "gstreamer" "$work/out.txt"; then echo "FAIL: a GStreamer message for noise.mp4:"; cat "$work/out.txt"; fail=1; fi
expect 2 "maps outside" -- "$granval" extract "$work/ok/clip.avi" --calibration "$cal" --set roi.x_max=2.0 --out "$work/x.h5"
expect 2 "'scale.floor'" -- "$granval" extract "$work/ok/clip.avi" --calibration "$cal" \
    --set 'scale.floor=[[10.0, 270.0], [10.0, 270.0]]' --out "$work/x.h5"
expect 2 "missing.toml" -- "$granval" extract "$work/ok/clip.avi" --calibration "$work/missing.toml" --out "$work/x.h5"
# No grains: a folder of blank frames.
mkdir -p "$work/blank"
ffmpeg -loglevel error -f lavfi -i color=c=0xc8c8c8:s=400x300 -frames:v 30 "$work/blank/frame_%03d.png"
expect 2 "no grains found" -- "$granval" extract "$work/blank" --calibration "$cal" --out "$work/x.h5"
# Never released: a still clip; with --t0 it extracts.
"$granval" render --analytic dry --duration 0 --still-frames 30 --out "$work/still" >/dev/null || exit 1
expect 2 "no release detected" -- "$granval" extract "$work/still/clip.avi" --calibration "$work/still/CAL.toml" --out "$work/x.h5"
expect 0 "release t0 = 0.1 s (given" -- "$granval" extract "$work/still/clip.avi" --calibration "$work/still/CAL.toml" --t0 0.1 --out "$work/x.h5"
# A release before the first frame can be given; 'auto' detects; anything else is refused.
expect 0 "release t0 = -0.05 s (given" -- "$granval" extract "$work/ok/clip.avi" --calibration "$cal" --t0 -0.05 --out "$work/x.h5"
expect 0 "(detected" -- "$granval" extract "$work/ok/clip.avi" --calibration "$cal" --t0 auto --set release.t0=0.3 --out "$work/x.h5"
expect 2 "expected seconds" -- "$granval" extract "$work/ok/clip.avi" --calibration "$cal" --t0 soon --out "$work/x.h5"
# Learned segmentation: the grain diameter missing; a column region without grains. Nothing is written.
expect 2 "tank.grain_diameter is missing or 0" -- "$granval" extract "$work/ok/clip.avi" --calibration "$cal" \
    --set segmentation.method=gmm --out "$work/learned.h5"
expect 2 "cannot be told from the background" -- "$granval" extract "$work/blank" --calibration "$cal" \
    --set tank.grain_diameter=0.004 --out "$work/learned.h5"
test ! -e "$work/learned.h5" || { echo "FAIL: a profile series was written for a failed extraction"; fail=1; }
# Floor points along a vertical line are named as degenerate, not as a region outside the frame.
expect 2 "degenerate floor points" -- "$granval" extract "$work/ok/clip.avi" --calibration "$cal" \
    --set 'scale.floor=[[10.0, 270.0], [10.0, 100.0]]' --out "$work/x.h5"
# Truncated: cut the file; the frames before the cut are kept.
cp "$work/ok/clip.avi" "$work/cut.avi"
truncate -s $(( $(stat -c %s "$work/cut.avi") * 2 / 3 )) "$work/cut.avi"
expect 0 "extract: " -- "$granval" extract "$work/cut.avi" --calibration "$cal" --out "$work/cut.h5"
test -s "$work/cut.h5" || { echo "FAIL: nothing written for the truncated clip"; fail=1; }
grep -q "last good frame" "$work/out.txt" && echo "ok: truncation reported" || echo "note: truncation not announced by the container"
exit $fail
