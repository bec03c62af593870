#!/usr/bin/env bash
# ptisim sweep, stress and merge end to end: a small sweep on the local
# worker pool; the same sweep emitted and run by GNU parallel gives the same
# merged table; bad input exits 2; a missing or corrupt job is reported and
# the rest merged. Jobs are tiny (60 frames at 320x240), so the table shows
# plumbing, not accuracy.
# Usage: ptisim_sweep_cli_test.sh PATH_TO_PTISIM
set -u
ptisim="$1"
source "$(dirname "$0")/cli_test_lib.sh"

tiny=(--frames 60 --size 320x240)

for cmd in sweep stress campaign merge bench; do
  check "help $cmd" run 0 "$cmd" --help
done

# Bad input: exit 2, named, nothing written.
check "bad --set exits 2" run 2 sweep --set slam.semantic.window "${tiny[@]}" --out "$tmp/bad1"
check "bad --set named" contains "--set"
check "bad range exits 2" run 2 sweep --set slam.semantic.window=8..6 --out "$tmp/bad2"
check "bad range named" contains "8..6"
check "bad seeds exit 2" run 2 sweep --seeds 0 --out "$tmp/bad3"
check "unknown scenario exits 2" run 2 stress --scenarios fog --out "$tmp/bad4"
check "unknown scenario named" contains "fog"
check "nothing written on bad input" test ! -e "$tmp/bad1" -a ! -e "$tmp/bad2" -a ! -e "$tmp/bad3" -a ! -e "$tmp/bad4"
# A key `ptisim run` rejects: the first job's exit 2 stops the sweep.
check "bad key stops the sweep with exit 2" run 2 sweep --set slam.no_such_key=1,2 "${tiny[@]}" --out "$tmp/bad5"
check "bad key: the job's message shown" contains "no_such_key"

# The local pool.
check "local sweep runs" run 0 sweep --set slam.semantic.window=6,10 --seeds 2 --jobs 2 "${tiny[@]}" --out "$tmp/local"
check "local sweep prints the Table 5 layout" contains "Table 5 layout"
check "local sweep shows the paper's N = 10 row" contains "671 / 637 / 34 ms"
check "local sweep wrote its files" test -s "$tmp/local/results.csv" -a -s "$tmp/local/summary.md" -a -s "$tmp/local/summary.json" -a -s "$tmp/local/jobs.txt"
check "local sweep wrote its report and plots" test -s "$tmp/local/report.md" -a -s "$tmp/local/sweep_error.png" -a -s "$tmp/local/sweep_time.png"
check "each run wrote its report and plots" test -s "$tmp/local/runs/job_0001/report.md" -a -s "$tmp/local/runs/job_0001/trajectory_top.png" -a -s "$tmp/local/runs/job_0001/ate_over_time.png"
check "four jobs, four reports" test "$(ls "$tmp"/local/runs/*/report.json | wc -l)" -eq 4
check "existing sweep folder refused" run 2 sweep --set slam.semantic.window=6,10 --seeds 2 "${tiny[@]}" --out "$tmp/local"
check "refusal says how to go on" contains "--resume"
check "resume with nothing left to do" run 0 sweep --set slam.semantic.window=6,10 --seeds 2 "${tiny[@]}" --out "$tmp/local" --resume
check "resume ran no job" contains "0 to run, 4 done before"
check "resume of a different sweep refused" run 2 sweep --set slam.semantic.window=6,12 --seeds 2 "${tiny[@]}" --out "$tmp/local" --resume

check "a quiet sweep" run 0 sweep --seeds 1 "${tiny[@]}" --quiet --out "$tmp/quiet"
check "a quiet sweep prints no line per job" bash -c "! grep -q '^\[1/1\]' '$tmp/out'"
check "a quiet sweep still prints the summary" contains "wrote $tmp/quiet"

# GNU parallel runs the emitted lines; merge gives the same table.
check "emit jobs" run 0 sweep --set slam.semantic.window=6,10 --seeds 2 "${tiny[@]}" --out "$tmp/par" --emit-jobs "$tmp/jobs.txt"
check "emit names parallel and sbatch" contains "sbatch"
check "four job lines" test "$(wc -l <"$tmp/jobs.txt")" -eq 4
check "a Slurm array script" grep -q -- "--array=1-4" "$tmp/jobs.txt.sbatch"
check "emit ran nothing" test "$(ls "$tmp/par/runs" | wc -l)" -eq 0
if command -v parallel >/dev/null; then
  check "GNU parallel runs the jobs" parallel --will-cite -j 2 <"$tmp/jobs.txt"
  check "merge of the parallel run" run 0 merge "$tmp/par" --out "$tmp/par_merged"
  deterministic "$tmp/local/results.csv" >"$tmp/local.det"
  deterministic "$tmp/par_merged/results.csv" >"$tmp/par.det"
  check "parallel and the local pool agree" same "$tmp/local.det" "$tmp/par.det"
else
  echo "FAIL: GNU parallel is not installed (tools/setup installs it)"; failed=$((failed + 1))
fi

# A corrupt and a missing job: reported, the rest merged.
cp -r "$tmp/local" "$tmp/broken"
echo "{ truncated" >"$tmp/broken/runs/job_0002/report.json"
rm -r "$tmp/broken/runs/job_0003"
check "merge with broken jobs" run 0 merge "$tmp/broken"
check "corrupt job reported" contains "job_0002: corrupt"
check "missing job reported" contains "job_0003: no report.json"
check "the rest merged" contains "| slam.semantic.window=6 | 1 |"
check "merge of a folder that is neither" run 2 merge "$tmp/broken/logs"
check "merge refuses to overwrite" run 2 merge "$tmp/local" --out "$tmp/local"

# Stress: the Table 7 layout.
check "stress runs" run 0 stress --scenarios normal,rapid_rotation --runs 1 "${tiny[@]}" --out "$tmp/stress"
check "stress prints the Table 7 layout" contains "Table 7 layout"
check "stress shows the paper's rapid rotation cell" contains "6/10, 0.2802 m"
check "stress wrote its plot" test -s "$tmp/stress/stress_ate.png" -a -s "$tmp/stress/report.md"

# Campaign: scenarios drawn at random, every one checked as a run before
# anything is written.
check "campaign refuses to fix a drawn key" run 2 campaign --set plan.radius_m=3 --out "$tmp/cbad1"
check "the drawn key is named" contains "plan.radius_m=3"
check "campaign refuses an unknown family" run 2 campaign --family giant --out "$tmp/cbad2"
check "campaign takes no --size (it draws it)" run 2 campaign --size 320x240 --out "$tmp/cbad3"
check "nothing written on bad campaign input" test ! -e "$tmp/cbad1" -a ! -e "$tmp/cbad2" -a ! -e "$tmp/cbad3"
# run's own flags reach every job, checked as run checks them.
check "run flags pass to every job" run 0 campaign --count 2 --campaign-seed 3 --hfov 60 --spp 2 --gnss rtk --mode realtime --render-in-turn --out "$tmp/cflags" --emit-jobs "$tmp/cflags.txt"
check "each job line carries them" test "$(grep -c -- "--mode realtime.*--hfov-deg 60 --spp 2 --gnss rtk --render-in-turn" "$tmp/cflags.txt")" -eq 2
touch "$tmp/rtk"  # a file named like a value is not taken for it
check "values stay values" bash -c "cd '$tmp' && '$ptisim' campaign --count 1 --gnss rtk --out cval --emit-jobs cval.txt >/dev/null && grep -q -- '--gnss rtk ' cval.txt"
check "a bad --hfov for the jobs exits 2" run 2 sweep --seeds 1 --hfov 500 --out "$tmp/sbadhfov"
check "a bad --hfov is named" contains "--hfov"
check "a bad --gnss for the jobs exits 2" run 2 stress --runs 1 --gnss gps --out "$tmp/sbadgnss"
check "nothing written for bad job flags" test ! -e "$tmp/sbadhfov" -a ! -e "$tmp/sbadgnss"
check "12 miniature scenarios are valid runs" run 0 campaign --count 12 --campaign-seed 3 --out "$tmp/cmini" --emit-jobs "$tmp/cmini.txt"
check "12 job lines" test "$(wc -l <"$tmp/cmini.txt")" -eq 12
check "the scenario is on the line" grep -q -- "--set plan.radius_m=.*--set plan.direction=.*--seed" "$tmp/cmini.txt"
check "8 full-size scenarios are valid runs" run 0 campaign --family full-size --count 8 --campaign-seed 3 --out "$tmp/cfull" --emit-jobs "$tmp/cfull.txt"
check "full-size flies both towers" test "$(grep -c tower_35kv_t "$tmp/cfull.txt")" -gt 0 -a "$(grep -c double_circuit "$tmp/cfull.txt")" -gt 0
check "the same campaign seed draws the same jobs" run 0 campaign --count 12 --campaign-seed 3 --out "$tmp/cmini2" --emit-jobs "$tmp/cmini2.txt"
sed "s#cmini2#cmini#g" "$tmp/cmini2.txt" >"$tmp/cmini2.renamed"
check "identical job lines" same "$tmp/cmini.txt" "$tmp/cmini2.renamed"
check "another campaign seed" run 0 campaign --count 12 --campaign-seed 4 --out "$tmp/cmini4" --emit-jobs "$tmp/cmini4.txt"
sed "s#cmini4#cmini#g" "$tmp/cmini4.txt" >"$tmp/cmini4.renamed"
check "other job lines" test "$(comm -12 <(sort "$tmp/cmini.txt") <(sort "$tmp/cmini4.renamed") | wc -l)" -eq 0
check "campaign runs" run 0 campaign --count 2 --campaign-seed 3 --frames 40 --jobs 2 --out "$tmp/camp"
check "campaign prints the distribution" contains "Campaign: 2 scenarios merged"
check "campaign names the worst with their command lines" contains "/runs/job_0001 >"
check "campaign wrote its report, plot and JSON" test -s "$tmp/camp/report.md" -a -s "$tmp/camp/campaign_ate_coverage.png" -a -s "$tmp/camp/results.csv"
check "summary.json has the campaign" grep -q '"campaign"' "$tmp/camp/summary.json"
check "campaign resumes" run 0 campaign --count 2 --campaign-seed 3 --frames 40 --out "$tmp/camp" --resume
check "resume ran no job" contains "0 to run, 2 done before"
check "merge of a campaign" run 0 merge "$tmp/camp"
check "merge prints the distribution" contains "Campaign: 2 scenarios merged"

# Bench: a run plus the Table 8 layout.
check "bench runs" run 0 bench "${tiny[@]}" --out "$tmp/bench"
check "bench prints the Table 8 layout" contains "Table 8 layout"
check "bench names the real-time factor" contains "real-time factor"
check "bench reports peak memory" contains "peak memory"

finish
