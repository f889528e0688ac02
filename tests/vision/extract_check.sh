#!/usr/bin/env bash
# extract_check.sh GRANVAL CHECKER WORKDIR FOOTAGE_DIR VIDEO [SURFACE_PX FRONT_PX T0_FRAMES]: extract a stored
# clip and score it against its truth (limits: surface and front RMSE in px, t0 in frames; 0.5 1.0 1.0 by default).
set -euo pipefail
granval=$1 checker=$2 work=$3 footage=$4 video=$5
limits=("${6:-0.5}" "${7:-1.0}" "${8:-1.0}")
rm -rf "$work" && mkdir -p "$work"
"$granval" extract "$footage/$video" --calibration "$footage/CAL.toml" --out "$work/profiles.h5"
"$checker" "$footage/truth.h5" "$work/profiles.h5" "${limits[@]}"
