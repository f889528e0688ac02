#!/usr/bin/env bash
# Replays the bad and extreme inputs of the reliability review through the real executable, each with its
# expected outcome: the exit code, a fragment of the message, and which files may exist afterwards.
#
#   scripts/torture.sh GRANVAL            the cheap trials (under a minute; the regression test torture_cheap)
#   scripts/torture.sh GRANVAL --full     also the slower ones (interruptions, file-size limits, larger runs)
#
# Every trial runs in a scratch folder of its own (mktemp -d), removed at the end unless KEEP=1. Exit 0 when
# every trial met its expectation; else the failed trials are listed and the exit code is 1.
set -uo pipefail
granval=${1:?usage: torture.sh GRANVAL [--full]}
full=0
[[ "${2:-}" == "--full" ]] && full=1
root=$(cd "$(dirname "$0")/.." && pwd)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/granval_torture.XXXXXX")
[[ "${KEEP:-0}" == 1 ]] || trap 'rm -rf "$scratch"' EXIT
cases=$root/data/cases
failed=()
trials=0

# trial NAME EXIT FRAGMENT [absent:FILE|present:FILE|readable:FILE ...] -- COMMAND...
#   (killed after trial_timeout seconds, 300 unless set for the call)
#   EXIT: the exit code wanted; FRAGMENT: a fixed string the output (stdout + stderr) must contain ('' for any).
#   absent:F must not exist afterwards; present:F must; readable:F must be a profile series that reads back.
trial() {
    local name=$1 want=$2 fragment=$3
    shift 3
    local checks=()
    while [[ $# -gt 0 && $1 != "--" ]]; do checks+=("$1"); shift; done
    shift
    trials=$((trials + 1))
    local log=$scratch/$name.log
    timeout "${trial_timeout:-300}" "$@" >"$log" 2>&1
    local rc=$? why=""
    [[ $rc -eq $want ]] || why="exit $rc, wanted $want"
    if [[ -z $why && -n $fragment ]] && ! grep -qF -- "$fragment" "$log"; then why="no '$fragment' in the output"; fi
    if [[ -z $why ]] && grep -qE "internal error|Segmentation|Assertion|AddressSanitizer|runtime error:" "$log"; then
        why="a crash or internal error"
    fi
    for c in "${checks[@]}"; do
        [[ -n $why ]] && break
        local kind=${c%%:*} file=${c#*:}
        case $kind in
            absent) [[ ! -e $file ]] || why="$file exists" ;;
            present) [[ -e $file ]] || why="$file is missing" ;;
            readable) # compare reads and validates both inputs before it looks at their roles
                [[ -e $file ]] && "$granval" compare "$file" "$file" --tolerances "$cases/dry_loose.toml" --out "$scratch/$name.readback" \
                    >"$scratch/$name.readback.log" 2>&1 ||
                    grep -q "input of compare" "$scratch/$name.readback.log" ||
                    why="$file does not read back as a profile series" ;;
        esac
    done
    if [[ -n $why ]]; then
        failed+=("$name: $why")
        echo "FAIL $name: $why"
        sed 's/^/    /' "$log" | tail -n 5
    else
        echo "ok   $name"
    fi
}

d=$scratch/sim
mkdir -p "$d"
db=$cases/dambreak.toml
dry=$cases/dry_loose.toml
quick="--dx 0.01 --quiet --set output.particles=false"

# --- simulate: values that slipped past validation are refused by key, before anything is written --------
trial dx_zero 2 "'sph.dx'" absent:$d/a/run.json -- "$granval" simulate "$db" --out "$d/a" --dx 0
trial end_time_zero 2 "'time.end'" absent:$d/a/run.json -- "$granval" simulate "$db" --out "$d/a" --end-time 0
trial end_time_inf 2 "'time.end'" absent:$d/a/run.json -- "$granval" simulate "$db" --out "$d/a" --set time.end=inf
trial interval_tiny 2 "output.interval" absent:$d/a/run.json -- \
    "$granval" simulate "$db" --out "$d/a" --set output.interval=1e-12
trial interval_inf 2 "output.interval" absent:$d/a/run.json -- \
    "$granval" simulate "$db" --out "$d/a" --set output.interval=inf
trial profile_dx_tiny 2 "output.profile_dx" absent:$d/a/run.json -- \
    "$granval" simulate "$db" --out "$d/a" --set output.profile_dx=1e-8
trial poisson_near_half 2 "soil.poisson_ratio" absent:$d/a/run.json -- \
    "$granval" simulate "$dry" --out "$d/a" --set soil.poisson_ratio=0.4999999
trial youngs_huge 2 "soil.youngs_modulus" absent:$d/a/run.json -- \
    "$granval" simulate "$dry" --out "$d/a" --set soil.youngs_modulus=1e300
trial youngs_inf 2 "soil.youngs_modulus" absent:$d/a/run.json -- \
    "$granval" simulate "$dry" --out "$d/a" --set soil.youngs_modulus=inf
trial density_tiny 2 "soil.density" absent:$d/a/run.json -- \
    "$granval" simulate "$dry" --out "$d/a" --set soil.density=1e-12
trial sound_speed_huge 2 "fluid.sound_speed" absent:$d/a/run.json -- \
    "$granval" simulate "$db" --out "$d/a" --set fluid.sound_speed=1e9
trial tank_inf 2 "tank.length" absent:$d/a/run.json -- "$granval" simulate "$db" --out "$d/a" --set tank.length=inf
trial unknown_key 2 "unknown key 'sph.dxx'" absent:$d/a/run.json -- \
    "$granval" simulate "$db" --out "$d/a" --set sph.dxx=0.01
trial missing_case 2 "/nonexistent/case.toml" -- "$granval" simulate /nonexistent/case.toml --out "$d/a"

# --- simulate: short runs whose outputs must be complete --------------------------------------------------
trial end_not_multiple 0 "" readable:$d/b/profiles.h5 present:$d/b/run.json -- \
    "$granval" simulate "$db" --out "$d/b" $quick --end-time 0.0037
grep -q '"time": 0.0037' "$d/b/run.json" 2>/dev/null || { failed+=("end_not_multiple: run.json does not end at 0.0037 s"); echo "FAIL end_not_multiple: run.json time"; }
trial end_below_interval 0 "" readable:$d/c/profiles.h5 -- \
    "$granval" simulate "$db" --out "$d/c" $quick --end-time 0.001
cp "$d/b/case.resolved.toml" "$d/resolved.before"
trial resume_refused 2 "" -- "$granval" simulate "$db" --out "$d/b" --quiet --set output.particles=false \
    --end-time 0.0037 --dx 0.02 --resume
cmp -s "$d/b/case.resolved.toml" "$d/resolved.before" ||
    { failed+=("resume_refused: case.resolved.toml was overwritten"); echo "FAIL resume_refused: case.resolved.toml changed"; }
trial tab_in_name 0 "" present:$d/e/run.json -- \
    "$granval" simulate "$db" --out "$d/e" $quick --end-time 0.002 --set 'case.name="tab	here"'
grep -qF 'tab\there' "$d/e/run.json" 2>/dev/null ||
    { failed+=("tab_in_name: the tab is not escaped in run.json"); echo "FAIL tab_in_name: run.json"; }
trial file_size_limit 2 "File too large" absent:$d/f/particles.h5 -- \
    bash -c "ulimit -f 100; exec '$granval' simulate '$db' --out '$d/f' --dx 0.005 --end-time 0.02 --quiet"

# --- extract: footage integrity ---------------------------------------------------------------------------
v=$scratch/vision
mkdir -p "$v"
"$granval" render --analytic dry --duration 0.2 --codec png --width 240 --height 150 --out "$v/png" >/dev/null 2>&1 ||
    { failed+=("render: the test clip could not be rendered"); echo "FAIL render"; }
"$granval" render --analytic dry --duration 0.2 --width 240 --height 150 --out "$v/avi" >/dev/null 2>&1
cal=$v/png/CAL.toml
frames=$(ls "$v/png/clip" 2>/dev/null | wc -l)
mk() { rm -rf "$v/$1" && cp -r "$v/png/clip" "$v/$1"; }
mk missing && rm -f "$v/missing/frame_00020.png"
trial folder_gap 0 "gaps 1 (1 frames missing)" readable:$v/missing.h5 -- \
    "$granval" extract "$v/missing" --calibration "$cal" --out "$v/missing.h5"
trial folder_gap_strict 2 "--strict" absent:$v/missing_strict.h5 -- \
    "$granval" extract "$v/missing" --calibration "$cal" --strict --out "$v/missing_strict.h5"
mk duplicate && cp "$v/duplicate/frame_00020.png" "$v/duplicate/frame_20.png"
trial folder_duplicate 2 "same frame number 20" absent:$v/duplicate.h5 -- \
    "$granval" extract "$v/duplicate" --calibration "$cal" --out "$v/duplicate.h5"
mk corrupt && truncate -s 300 "$v/corrupt/frame_00021.png"
trial folder_corrupt 0 "skipped 1" readable:$v/corrupt.h5 -- \
    "$granval" extract "$v/corrupt" --calibration "$cal" --out "$v/corrupt.h5"
trial folder_corrupt_strict 2 "cannot be decoded" absent:$v/corrupt_strict.h5 -- \
    "$granval" extract "$v/corrupt" --calibration "$cal" --strict --out "$v/corrupt_strict.h5"
mk resized && ffmpeg -loglevel error -y -i "$v/png/clip/frame_00022.png" -vf scale=120:75 "$v/resized/frame_00022.png"
trial folder_resized 0 "skipped 1" readable:$v/resized.h5 -- \
    "$granval" extract "$v/resized" --calibration "$cal" --out "$v/resized.h5"
trial frame_size_mismatch 2 "made for 480 x 300 px" absent:$v/size.h5 -- \
    "$granval" extract "$v/png/clip" --calibration "$cal" --set video.frame_width=480 \
    --set video.frame_height=300 --out "$v/size.h5"
trial t0_after_clip 2 "later than the clip's last frame" absent:$v/late.h5 -- \
    "$granval" extract "$v/png/clip" --calibration "$cal" --t0 100 --out "$v/late.h5"
head -c 20000 /dev/urandom >"$v/noise.mp4"
trial undecodable_video 2 "noise.mp4" absent:$v/noise.h5 -- \
    "$granval" extract "$v/noise.mp4" --calibration "$v/avi/CAL.toml" --out "$v/noise.h5"
grep -qi gstreamer "$scratch/undecodable_video.log" &&
    { failed+=("undecodable_video: a GStreamer message"); echo "FAIL undecodable_video: GStreamer"; }
# A video with one frame dropped keeps its timestamps: a gap, not a shift.
ffmpeg -loglevel error -y -i "$v/avi/clip.avi" -vf "select='not(eq(n\,20))'" -fps_mode passthrough \
    -c:v mjpeg -q:v 2 "$v/dropped.mkv"
trial video_gap 0 "gaps 1" readable:$v/dropped.h5 -- \
    "$granval" extract "$v/dropped.mkv" --calibration "$v/avi/CAL.toml" --out "$v/dropped.h5"
trial video_gap_strict 2 "--strict" absent:$v/dropped_strict.h5 -- \
    "$granval" extract "$v/dropped.mkv" --calibration "$v/avi/CAL.toml" --strict --out "$v/dropped_strict.h5"

# --- compare ---------------------------------------------------------------------------------------------
# (compare makes its report folder first; a failed comparison leaves it without a report)
trial compare_grid_tiny 2 "grid" absent:$d/cmp/index.html absent:$d/cmp/scores.json -- \
    "$granval" compare "$v/missing.h5" "$d/b/profiles.h5" --tolerances "$cases/dry_loose.toml" --grid-dx 1e-9 \
    --out "$d/cmp"
trial compare_missing 2 "missing.h5" -- "$granval" compare "$d/missing.h5" "$d/b/profiles.h5" \
    --tolerances "$cases/dry_loose.toml" --out "$d/cmp2"

# --- calibrate: folded and mirrored homographies ----------------------------------------------------------
pts=(--image-point 100,400 --image-point 500,400 --image-point 500,100 --image-point 100,100)
trial homography_folded 2 "folds" absent:$v/fold.toml -- \
    "$granval" calibrate "${pts[@]}" --tank-point 0,0 --tank-point 0.3,0 --tank-point 0,0.1 --tank-point 0.3,0.1 \
    --gate-x 0.06 --roi 0,0.3,0.1 --out "$v/fold.toml"
trial homography_mirrored 2 "reverses orientation" absent:$v/mirror.toml -- \
    "$granval" calibrate "${pts[@]}" --tank-point 0.3,0 --tank-point 0,0 --tank-point 0,0.1 --tank-point 0.3,0.1 \
    --gate-x 0.06 --roi 0,0.3,0.1 --out "$v/mirror.toml"
trial homography_ok 0 "homography map" present:$v/ok.toml -- \
    "$granval" calibrate "${pts[@]}" --tank-point 0,0 --tank-point 0.3,0 --tank-point 0.3,0.1 --tank-point 0,0.1 \
    --gate-x 0.06 --roi 0,0.3,0.1 --frame-size 640x480 --out "$v/ok.toml"
grep -q "frame_width = 640" "$v/ok.toml" 2>/dev/null ||
    { failed+=("homography_ok: the frame size is not recorded"); echo "FAIL homography_ok: frame size"; }

if ((full)); then
    # --- the slower trials: Ctrl-C and resume, checkpoints that cannot be written, a truncated clip --------
    # A run of about 2.4e6 particle-steps: half a second on two quiet cores, many minutes on a loaded machine.
    long_timeout=1800
    # sigint.sh READY DELAY CMD...: runs CMD, sends it SIGINT DELAY seconds after the file READY exists, and
    # exits with CMD's code. A run that ends before the signal exits 0, and a trial that wanted 130 fails.
    cat >"$scratch/sigint.sh" <<'EOF2'
ready=$1 delay=$2
shift 2
"$@" &
p=$!
for ((i = 0; i < 3000; i++)); do [[ -e $ready ]] && break; kill -0 $p 2>/dev/null || break; sleep 0.1; done
sleep "$delay"
kill -INT $p 2>/dev/null
wait $p
EOF2
    long=(simulate "$db" --dx 0.003 --end-time 0.3 --quiet --set output.particles=false)
    often=(--set output.checkpoint_interval=0.05) # a periodic checkpoint every 0.05 s of wall time
    trial_timeout=$long_timeout trial uninterrupted 0 "" readable:$d/whole/profiles.h5 -- \
        "$granval" "${long[@]}" --out "$d/whole"
    # Ctrl-C in the middle of a run (right after its first periodic checkpoint): exit 130 with a checkpoint,
    # the outputs so far, and run.json saying they are an interrupted run's.
    trial interrupt 130 "checkpoint written, continue with --resume" present:$d/cut/checkpoint.h5 -- \
        bash "$scratch/sigint.sh" "$d/cut/checkpoint.h5" 0 "$granval" "${long[@]}" "${often[@]}" --out "$d/cut"
    grep -q '"status": "interrupted"' "$d/cut/run.json" 2>/dev/null ||
        { failed+=("interrupt: run.json does not say interrupted"); echo "FAIL interrupt: run.json status"; }
    # A checkpoint, once written, survives a failed write after it. Resumed under a file-size limit below the
    # checkpoint's size, the next checkpoint cannot be written: periodic (the run stops with an error) or
    # on Ctrl-C (the error says --resume continues from the previous one). The old one stays, unchanged.
    kept=$(cksum <"$d/cut/checkpoint.h5" 2>/dev/null)
    blocks=$(($(stat -c %s "$d/cut/checkpoint.h5" 2>/dev/null || echo 2048) / 2048))
    trial checkpoint_fails_periodic 2 "checkpoint.h5 at t = " present:$d/cut/checkpoint.h5 -- \
        bash -c "ulimit -f $blocks; exec '$granval' ${long[*]@Q} ${often[*]@Q} --out '$d/cut' --resume"
    [[ $(cksum <"$d/cut/checkpoint.h5" 2>/dev/null) == "$kept" ]] ||
        { failed+=("checkpoint_fails_periodic: the kept checkpoint changed"); echo "FAIL checkpoint_fails_periodic: checkpoint changed"; }
    rm -f "$d/cut/case.resolved.toml" # the resumed run writes it again: the sign that it has started
    trial checkpoint_fails_interrupt 2 "is kept, --resume continues from it" present:$d/cut/checkpoint.h5 -- \
        bash -c "ulimit -f $blocks; exec bash '$scratch/sigint.sh' '$d/cut/case.resolved.toml' 0.3 '$granval' \
                 ${long[*]@Q} --out '$d/cut' --resume"
    [[ $(cksum <"$d/cut/checkpoint.h5" 2>/dev/null) == "$kept" ]] ||
        { failed+=("checkpoint_fails_interrupt: the kept checkpoint changed"); echo "FAIL checkpoint_fails_interrupt: checkpoint changed"; }
    # --resume from the kept checkpoint completes the run to the uninterrupted run's state, to the last bit
    # (every column of diagnostics.csv but the last, wall_time).
    trial_timeout=$long_timeout trial interrupt_resume 0 "" readable:$d/cut/profiles.h5 \
        absent:$d/cut/checkpoint.h5 -- "$granval" "${long[@]}" --out "$d/cut" --resume
    physics() { awk -F, -v OFS=, '{NF--; print}' "$1"; }
    cmp -s <(physics "$d/whole/diagnostics.csv") <(physics "$d/cut/diagnostics.csv") ||
        { failed+=("interrupt_resume: the diagnostics differ from the uninterrupted run's"); echo "FAIL interrupt_resume: diagnostics"; }
    # Ctrl-C with no room for the first checkpoint: an error that says the run cannot be resumed, and no
    # checkpoint (nor a partial one under another name) left behind.
    trial interrupt_no_room 2 "no checkpoint exists, the run cannot be resumed" absent:$d/g/checkpoint.h5 -- \
        bash -c "ulimit -f 32; exec bash '$scratch/sigint.sh' '$d/g/case.resolved.toml' 0.3 '$granval' \
                 ${long[*]@Q} --out '$d/g'"
    ! ls "$d/g" 2>/dev/null | grep -q checkpoint ||
        { failed+=("interrupt_no_room: a partial checkpoint is left"); echo "FAIL interrupt_no_room: $(ls "$d/g")"; }
    # A clip cut off at two thirds of its bytes: the frames before the cut, and a word that it was truncated.
    "$granval" render --analytic water --cloud --duration 0.5 --out "$v/water" >/dev/null 2>&1
    cp "$v/water/clip.avi" "$v/cut.avi" && truncate -s $(($(stat -c %s "$v/cut.avi") * 2 / 3)) "$v/cut.avi"
    trial video_truncated 0 "truncated" readable:$v/cut.h5 -- \
        "$granval" extract "$v/cut.avi" --calibration "$v/water/CAL.toml" --out "$v/cut.h5"
    trial video_truncated_strict 2 "truncated" absent:$v/cut_strict.h5 -- \
        "$granval" extract "$v/cut.avi" --calibration "$v/water/CAL.toml" --strict --out "$v/cut_strict.h5"
fi

echo "torture: $trials trials, ${#failed[@]} failed"
for f in "${failed[@]}"; do echo "  $f"; done
((${#failed[@]} == 0))
