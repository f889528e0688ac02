#!/usr/bin/env bash
# libvision speed (docs/benchmarks.md, "libvision"): renders a 1696 x 1710 clip of the analytic dry collapse
# (200 frames at 500 fps, MJPEG quality 90), transcodes it to H.264 at a camera-like bitrate (libx264 CRF 12;
# OpenCV's own H.264 writer smooths the sensor noise away and decodes unrealistically fast), then, pinned to
# two cores, measures for each file the raw decode rate and the extraction rate (medians of three runs).
# Usage: scripts/bench-vision.sh [WORKDIR]   (after scripts/build.sh; needs ffmpeg)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bench=$root/build/bench/bench_vision
work=${1:-$root/out/bench-vision}
[[ -e $work/mjpg/CAL.toml ]] || "$bench" render "$work/mjpg" 200 mjpg
if [[ ! -e $work/h264/bench.mp4 ]]; then
    mkdir -p "$work/h264"
    cp "$work/mjpg/CAL.toml" "$work/h264/"
    ffmpeg -loglevel error -y -i "$work/mjpg/bench.avi" -c:v libx264 -preset fast -crf 12 -pix_fmt yuv420p \
        "$work/h264/bench.mp4"
fi
for codec in mjpg h264; do
    taskset -c 0,1 "$bench" run "$work/$codec"
done
# The learned segmentation (docs/benchmarks.md, "The learned segmentation") and the QA overlay's cost.
taskset -c 0,1 "$bench" run "$work/mjpg" gmm
taskset -c 0,1 "$bench" run "$work/mjpg" ratio overlay
