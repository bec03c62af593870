#!/usr/bin/env bash
# Hostile but honest input to ptisim (issue 23): --force never destroys what
# ptisim did not write or what a command reads, killed runs leave nothing
# behind for long, a --set no input reads is an error, numeric options are
# finite and in range, and YAML files that say nothing or say a field twice
# are refused. Every refusal exits 2 and writes nothing.
# Usage: ptisim_hardening_cli_test.sh PATH_TO_PTISIM
set -u
ptisim="$1"
source "$(dirname "$0")/cli_test_lib.sh"
tiny=(--frames 2 --size 64x48)

# --- Data that is never destroyed -------------------------------------------
check "render a sequence" run 0 render "${tiny[@]}" --out "$tmp/seq"
check "it carries the output marker" test -f "$tmp/seq/.ptisim-output"
check "--force replaces a ptisim output" run 0 render "${tiny[@]}" --out "$tmp/seq" --force
check "slam --out = its --sequence is refused" \
  run 2 slam --sequence "$tmp/seq" --out "$tmp/seq" --force
check "... naming the input" contains "an input of this command"
check "... the sequence is intact" test -s "$tmp/seq/rgb.txt"
cp scenes/miniature_t_tower.yaml "$tmp/seq/s.yaml"
check "render into the folder holding its scene is refused" \
  run 2 render "${tiny[@]}" --scene "$tmp/seq/s.yaml" --out "$tmp/seq" --force
check "... the scene is intact" test -s "$tmp/seq/s.yaml"
mkdir -p "$tmp/user" && echo mine >"$tmp/user/keep.txt"
for cmd in "render ${tiny[*]}" "snapshot --size 64x48 --from 3,0,1.5 --look-at 0,0,1" \
    "views --size 64x48"; do
  # shellcheck disable=SC2086
  check "$cmd --force on a user's folder is refused" run 2 $cmd --out "$tmp/user" --force
  check "... naming why" contains "ptisim did not write this folder"
done
check "... the user's file is kept" test -s "$tmp/user/keep.txt"
echo mine >"$tmp/afile"
check "--force on a file as an output folder is refused" \
  run 2 render "${tiny[@]}" --out "$tmp/afile" --force
check "... the file is kept" grep -q mine "$tmp/afile"
check "objects --out its own scene is refused" \
  run 2 objects --scene "$tmp/seq/s.yaml" --out "$tmp/seq/s.yaml" --force
check "... the scene is intact" grep -q tower "$tmp/seq/s.yaml"

# A killed run's staging folder (its process gone) goes with the next run.
sleep 0 & gone=$!; wait "$gone"
mkdir -p "$tmp/.seq2.partial-$gone/rgb" "$tmp/.seq2.partial-1"
check "a run after a killed one" run 0 render "${tiny[@]}" --out "$tmp/seq2"
check "... removes the dead run's staging" test ! -e "$tmp/.seq2.partial-$gone"
check "... keeps a live process's" test -d "$tmp/.seq2.partial-1"

# merge: the same runs twice, and a report that is not a run's.
check "a run to merge" run 0 run --frames 30 --size 160x120 --out "$tmp/runA"
check "merge counts one run" run 0 merge "$tmp/runA"
check "merge of the same folder twice is refused" run 2 merge "$tmp/runA" "$tmp/runA/"
check "... naming it" contains "the same runs"
mkdir -p "$tmp/junk" && echo '{"ate": 1}' >"$tmp/junk/report.json"
check "merge of a junk report.json is refused" run 2 merge "$tmp/runA" "$tmp/junk"
check "... by name" contains "junk/report.json is not a ptisim run report"

# --- Overrides that cannot be misspelt --------------------------------------
for set in bogus.key=1 Scene.tower.body_height_m=3 segmenter.x=1; do
  check "render --set $set is refused" run 2 render "${tiny[@]}" --set "$set" --out "$tmp/o1"
  check "... listing the prefixes" contains "scene., plan., lighting."
  check "run --set $set is refused" run 2 run "${tiny[@]}" --set "$set" --out "$tmp/o1"
  check "objects --set $set is refused" run 2 objects --set "$set"
  check "slam --set $set is refused" run 2 slam --sequence "$tmp/seq" --set "$set" --out "$tmp/o1"
done
check "slam --set scene.x is refused too" \
  run 2 slam --sequence "$tmp/seq" --set scene.tower.panels=3 --out "$tmp/o1"
check "a misspelt field under a known prefix is refused" \
  run 2 render "${tiny[@]}" --set plan.radius=3 --out "$tmp/o1"
check "... naming it" contains "'radius'"
check "a fast_threshold below the default min_fast_threshold is refused" \
  run 2 slam --sequence "$tmp/seq" --set slam.orb.fast_threshold=2 --out "$tmp/o1"
check "... naming it" contains "'orb.fast_threshold'"
check "a min_inliers above the default min_inliers_after_reloc is refused" \
  run 2 slam --sequence "$tmp/seq" --set slam.tracking.min_inliers=60 --out "$tmp/o1"
check "a geo_refit_after below the default geo_refit_best is refused" \
  run 2 slam --sequence "$tmp/seq" --set slam.semantic.geo_refit_after=2 --out "$tmp/o1"
check "... naming it" contains "'semantic.geo_refit_after'"
check "a geo_refit_best above geo_refit_after is refused" \
  run 2 slam --sequence "$tmp/seq" --set slam.semantic.geo_refit_best=13 --out "$tmp/o1"
check "nothing written by any of them" test ! -e "$tmp/o1"
check "sweep --set without slam. is refused" \
  run 2 sweep --set semantic.window=6,10 --emit-jobs "$tmp/jobs.txt" --out "$tmp/sw"
check "... naming the job and the key" contains "job_0001 (semantic.window=6)"
check "stress checks its jobs' files" \
  run 2 stress --plan "$tmp/none.yaml" --runs 1 --emit-jobs "$tmp/jobs.txt" --out "$tmp/sw"
check "sweep checks its jobs' size" \
  run 2 sweep --size 8x8 --emit-jobs "$tmp/jobs.txt" --out "$tmp/sw"
check "sweep checks its jobs' plan fields" \
  run 2 sweep --set plan.laps=0,1 --emit-jobs "$tmp/jobs.txt" --out "$tmp/sw"
check "... nothing written" bash -c "[ ! -e '$tmp/sw' ] && [ ! -e '$tmp/jobs.txt' ]"
check "a good sweep emits its jobs" \
  run 0 sweep --set slam.semantic.window=6,10 --emit-jobs "$tmp/jobs.txt" --out "$tmp/sw"

# Lighting and settings files that say nothing, or a field twice.
: >"$tmp/empty.yaml"
printf '# nothing but a comment\n' >"$tmp/comment.yaml"
for file in "$tmp/empty.yaml" "$tmp/comment.yaml" /dev/null "$tmp/user"; do
  check "lighting $file is refused" run 2 render "${tiny[@]}" --lighting "$file" --out "$tmp/o2"
  check "--config $file is refused" run 2 slam --sequence "$tmp/seq" --config "$file" --out "$tmp/o2"
done
mkfifo "$tmp/fifo.yaml"
check "a FIFO as --config is refused at once" timeout 20 bash -c \
  "'$ptisim' slam --sequence '$tmp/seq' --config '$tmp/fifo.yaml' --out '$tmp/o2' >'$tmp/out' 2>&1; [ \$? -eq 2 ]"
check "... naming it" contains "not a regular file"
check "a FIFO as --plan is refused at once" timeout 20 bash -c \
  "'$ptisim' render ${tiny[*]} --plan '$tmp/fifo.yaml' --out '$tmp/o2' >'$tmp/out' 2>&1; [ \$? -eq 2 ]"
check "a FIFO as --vocabulary is refused at once" timeout 20 bash -c \
  "'$ptisim' slam --sequence '$tmp/seq' --vocabulary '$tmp/fifo.yaml' --out '$tmp/o2' >'$tmp/out' 2>&1; [ \$? -eq 2 ]"
check "... naming it" contains "FIFO"
printf 'profile: normal\nprofile: against_sun\n' >"$tmp/twice.yaml"
check "a field given twice is refused" run 2 render "${tiny[@]}" --lighting "$tmp/twice.yaml" --out "$tmp/o2"
check "... naming both lines" contains "twice.yaml:2:1: field 'profile': field given twice (first on line 1)"
check "nothing written" test ! -e "$tmp/o2"

# --- Numeric options: finite and in range -----------------------------------
for cmd in "render ${tiny[*]}" "run ${tiny[*]}" "views --size 64x48" \
    "snapshot --size 64x48 --from 3,0,1.5 --look-at 0,0,1"; do
  # shellcheck disable=SC2086
  check "$cmd --hfov nan is refused" run 2 $cmd --hfov nan --out "$tmp/o3"
  check "... naming the option" contains "--hfov"
done
for bad in "--radius 0" "--radius nan" "--radius 1e300" "--height inf" "--target-height -inf"; do
  # shellcheck disable=SC2086
  check "views $bad is refused" run 2 views --size 64x48 $bad --out "$tmp/o3"
done
for bad in "--camera 1e300,0,0,0,0,0" "--camera 3,0,1.5,1e9,0,0" "--from 1e300,0,0 --look-at 0,0,1"; do
  # shellcheck disable=SC2086
  check "snapshot $bad is refused" run 2 snapshot --size 64x48 $bad --out "$tmp/o3"
  check "... naming the bound" contains "must lie in"
done
check "--sun 1e300 45 is refused" run 2 snapshot --size 64x48 --camera 3,0,1.5,180,-10,0 --sun "1e300 45" --out "$tmp/o3"
check "a plan centre at 1e300 m is refused" \
  run 2 render "${tiny[@]}" --set "plan.centre=[1e300,0]" --out "$tmp/o3"
check "... naming the field" contains "field 'centre'"
check "--survey-sigma nan is refused" run 2 render "${tiny[@]}" --survey-sigma nan --out "$tmp/o3"
check "--seed -1 is refused" run 2 render "${tiny[@]}" --seed -1 --out "$tmp/o3"
check "--seed 2^64 is refused" run 2 render "${tiny[@]}" --seed 18446744073709551616 --out "$tmp/o3"
check "sweep --seeds '' is refused" run 2 sweep --seeds "" --emit-jobs "$tmp/j2.txt" --out "$tmp/o3"
check "sweep --seeds 1e9 is refused" run 2 sweep --seeds 1000000000 --emit-jobs "$tmp/j2.txt" --out "$tmp/o3"
check "... naming the limit" contains "[1, 10000]"
check "eval --max-dt-ms nan is refused" run 2 eval --estimate x --truth y --max-dt-ms nan
check "nothing written" bash -c "[ ! -e '$tmp/o3' ] && [ ! -e '$tmp/j2.txt' ]"

# A plan whose safety check would take minutes is refused at once.
printf 'type: circumvolant\nscene: %s/scenes/miniature_t_tower.yaml\nradius_m: 1000\nlaps: 100\nduration_s: 6000\ncheck_step_m: 0.001\nsafety_distance_m: 0.5\n' \
  "$PWD" >"$tmp/long.yaml"
check "a 628 km check at 1 mm is refused" \
  timeout 60 bash -c "'$ptisim' render ${tiny[*]} --plan '$tmp/long.yaml' --out '$tmp/o4' >'$tmp/out' 2>&1; [ \$? -eq 2 ]"
check "... naming the limit" contains "at most 5000000"

finish
