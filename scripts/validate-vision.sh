#!/usr/bin/env bash
# libvision accuracy study (docs/validation.md, "Extraction from footage"): renders the analytic
# collapse over a range of noise and blur, dry and under water (with a grain cloud), both flow directions,
# plus perspective tilt and H.264, extracts each clip with the real executable and scores it against the
# truth. Prints a Markdown table; exits 1 when a clip misses a target (surface RMSE <= 0.5 px, front RMSE
# <= 1 px, t0 within 1 frame). Usage: scripts/validate-vision.sh [WORKDIR]  (after scripts/build.sh)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
granval=$root/build/apps/granval
checker=$root/build/tests/vision/vision_accuracy
work=${1:-$root/out/validate-vision}
mkdir -p "$work"
size=(--width 640 --height 400 --fps 250 --duration 0.5)
echo "| medium | direction | noise (grey) | blur (px) | extra | surface RMSE (px) | surface max (px) | front RMSE (px) | front max (px) | t0 error (frames) | result |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
status=0
run() { # run NAME MEDIUM DIR NOISE BLUR EXTRA...
    local name=$1 medium=$2 dir=$3 noise=$4 blur=$5
    shift 5
    local extra=("$@")
    local d=$work/$name
    rm -rf "$d"
    local cloud=()
    [[ $medium == water ]] && cloud=(--cloud)
    "$granval" render --analytic "$medium" --flow-direction "$dir" --noise "$noise" --blur "$blur" "${size[@]}" \
        "${cloud[@]}" "${extra[@]}" --out "$d/footage" >/dev/null
    local video
    video=$(find "$d/footage" -maxdepth 1 \( -name 'clip.avi' -o -name 'clip.mp4' -o -name clip -type d \) | head -n1)
    if ! "$granval" extract "$video" --calibration "$d/footage/CAL.toml" --out "$d/profiles.h5" >"$d/extract.log" 2>&1; then
        printf '| %s | %+d | %s | %s | %s | - | - | - | - | - | FAIL: %s |\n' "$medium" "$dir" "$noise" "$blur" \
            "${extra[*]:-}" "$(tail -n1 "$d/extract.log" | cut -c1-120)"
        status=1
        return
    fi
    local line rc=0
    line=$("$checker" "$d/footage/truth.h5" "$d/profiles.h5" 0.5 1.0 1.0) || rc=$?
    local s smax f fmax t0
    s=$(sed -n 's/.*surface_rmse_px=\([^ ]*\).*/\1/p' <<<"$line" | head -n1)
    smax=$(sed -n 's/.*surface_max_px=\([^ ]*\).*/\1/p' <<<"$line" | head -n1)
    f=$(sed -n 's/.*front_rmse_px=\([^ ]*\).*/\1/p' <<<"$line" | head -n1)
    fmax=$(sed -n 's/.*front_max_px=\([^ ]*\).*/\1/p' <<<"$line" | head -n1)
    t0=$(sed -n 's/.*t0_error_frames=\([^ ]*\).*/\1/p' <<<"$line" | head -n1)
    local verdict=pass
    ((rc == 0)) || { verdict=FAIL; status=1; }
    printf '| %s | %+d | %s | %s | %s | %.3f | %.2f | %.3f | %.2f | %.3f | %s |\n' "$medium" "$dir" "$noise" "$blur" \
        "${extra[*]:-}" "$s" "$smax" "$f" "$fmax" "$t0" "$verdict"
}
for medium in dry water; do
    for dir in 1 -1; do
        for noise in 1 4 8; do
            for blur in 0.5 1.5; do
                run "${medium}_${dir}_n${noise}_b${blur}" "$medium" "$dir" "$noise" "$blur" --seed 7
            done
        done
    done
done
run dry_tilt dry 1 2 0.8 --tilt 12
run water_tilt water -1 2 0.8 --tilt 12
run dry_lens dry 1 2 0.8 --lens-k1 -0.12
run dry_h264 dry 1 4 1.0 --codec h264
run water_h264 water 1 4 1.0 --codec h264
run dry_mjpg_q60 dry -1 4 1.0 --quality 60
exit $status
