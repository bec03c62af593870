#!/usr/bin/env bash
# The README's five-minute tour, run as written: every `build/tools/ptisim`
# line of the fenced block under "## A five-minute tour", with /tmp/ turned
# into a scratch folder and, to keep CI short, `--frames 60` added to the
# lines that fly the whole 60 s orbit (sweep, run). Fails when a line no
# longer runs or writes what the tour says it does.
# Usage: readme_tour_test.sh PATH_TO_PTISIM   (from the repository root)
set -u
ptisim="$1"
source "$(dirname "$0")/cli_test_lib.sh"

tour=$(awk '/^## A five-minute tour/ { on = 1; next }
            on && /^## / { exit }
            on && /^```/ { block = !block; next }
            on && block && /^build\/tools\/ptisim / { print }' README.md)
check "the README has a tour" test "$(grep -c . <<<"$tour")" -ge 5

while IFS= read -r line; do
  [ -n "$line" ] || continue
  words=()
  eval "words=(${line#build/tools/ptisim })"  # the README's own quoting
  args=()
  for w in "${words[@]}"; do args+=("${w//\/tmp\//$tmp/}"); done
  case "${args[0]}" in sweep | run) args+=(--frames 60) ;; esac
  check "tour: ${line:0:90}" run 0 "${args[@]}"
done <<<"$tour"

check "1 wrote a sequence" test -s "$tmp/seq/rgb.txt" -a -s "$tmp/seq/groundtruth.txt" -a -s "$tmp/seq/camera.yaml"
check "2 wrote a trajectory and report" test -s "$tmp/slam/trajectory.txt" -a -s "$tmp/slam/report.json"
check "4 wrote the sweep's table" test -s "$tmp/sweep/summary.md" -a "$(ls "$tmp"/sweep/runs/*/report.json | wc -l)" -eq 4
check "5 wrote the run's report" test -s "$tmp/run/report.json" -a -s "$tmp/run/report.md"

finish
