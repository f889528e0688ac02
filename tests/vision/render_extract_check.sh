#!/usr/bin/env bash
# render_extract_check.sh GRANVAL CHECKER WORKDIR RENDER-ARGS...: render a clip, extract it with the real
# executable, score it against the truth. VISION_LIMITS="surface_px front_px t0_frames" overrides the
# limits (default "0.5 1.0 1.0").
set -euo pipefail
granval=$1 checker=$2 work=$3
shift 3
rm -rf "$work" && mkdir -p "$work"
"$granval" render "$@" --out "$work/footage"
video=$(find "$work/footage" -maxdepth 1 \( -name 'clip.avi' -o -name 'clip.mp4' -o -name 'clip' -type d \) | head -n1)
"$granval" extract "$video" --calibration "$work/footage/CAL.toml" --out "$work/profiles.h5" --overlay "$work/qa.avi" --csv "$work/profiles.csv"
test -s "$work/qa.avi"
# A thinned, smaller overlay (every 4th frame, scaled down by a whole factor to at most 160 px) is a smaller file.
"$granval" extract "$video" --calibration "$work/footage/CAL.toml" --out "$work/profiles_thin.h5" \
    --overlay "$work/qa_thin.avi" --overlay-every 4 --overlay-width 160 > /dev/null
test -s "$work/qa_thin.avi"
[ "$(stat -c %s "$work/qa_thin.avi")" -lt "$(stat -c %s "$work/qa.avi")" ] || { echo "thinned overlay not smaller" >&2; exit 1; }
test -s "$work/profiles.csv"
# shellcheck disable=SC2086
"$checker" "$work/footage/truth.h5" "$work/profiles.h5" ${VISION_LIMITS:-0.5 1.0 1.0}
