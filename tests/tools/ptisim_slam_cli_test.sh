#!/usr/bin/env bash
# End-to-end checks of `ptisim slam`, `ptisim run` and their agreement: the
# same frames through render + slam give the trajectory of run, lockstep runs
# repeat bit for bit, and bad sequences fail with exit code 2 naming the file.
# Usage: ptisim_slam_cli_test.sh PATH_TO_PTISIM
set -u
ptisim="$1"
source "$(dirname "$0")/cli_test_lib.sh"

for cmd in slam run; do
  check "help $cmd" run 0 "$cmd" --help
  check "help $cmd mentions --out" contains "--out"
done

flight=(--size 320x240 --set plan.duration_s=20 --frames 120)
check "render a short sequence" run 0 render "${flight[@]}" --format tum --quiet --out "$tmp/seq"
check "slam on it" run 0 slam --sequence "$tmp/seq" --out "$tmp/slam"
check "slam reports ATE" contains "resultant"
check "slam scores the sequence's gnss.csv (Table 2's GPS rows)" contains "ours GPS-alignment resultant"
check "... in report.json" grep -q '"gps_alignment"' "$tmp/slam/report.json"
check "run the same flight" run 0 run "${flight[@]}" --out "$tmp/run1"
check "run prints the paper's row" contains "PTI-SLAM"
check "run writes report.json" test -s "$tmp/run1/report.json"
check "report has ate.sim3.rmse_m" grep -q '"rmse_m"' "$tmp/run1/report.json"
check "run writes lighting.csv like render's" same "$tmp/seq/lighting.csv" "$tmp/run1/lighting.csv"
check "slam writes its report and plots" test -s "$tmp/slam/report.md" -a -s "$tmp/slam/ate_over_time.png"
check "render+slam == run" same "$tmp/slam/trajectory.txt" "$tmp/run1/trajectory.txt"
check "run again" run 0 run "${flight[@]}" --out "$tmp/run2"
check "lockstep runs identical" same "$tmp/run1/trajectory.txt" "$tmp/run2/trajectory.txt"
check "existing output refused" run 2 run "${flight[@]}" --out "$tmp/run2"

# Bad sequences: exit 2, the file named, nothing written.
check "missing sequence exits 2" run 2 slam --sequence "$tmp/none" --out "$tmp/o1"
check "missing sequence named" contains "$tmp/none"
cp -r "$tmp/seq" "$tmp/corrupt"
printf '# rgb\n0.000 rgb/missing.png\nnot a line\n' >"$tmp/corrupt/rgb.txt"
check "corrupt rgb.txt exits 2" run 2 slam --sequence "$tmp/corrupt" --out "$tmp/o2"
check "corrupt rgb.txt named" contains "rgb.txt"
check "no partial output" test ! -e "$tmp/o2"
cp -r "$tmp/seq" "$tmp/noimage"
rm "$tmp/noimage/rgb/"$(ls "$tmp/noimage/rgb" | sed -n 5p)
check "missing image exits 2" run 2 slam --sequence "$tmp/noimage" --out "$tmp/o3"
check "missing image named" contains ".png"
check "no partial output after a missing image" test ! -e "$tmp/o3"
check "bad --mode exits 2" run 2 slam --sequence "$tmp/seq" --mode fast --out "$tmp/o4"
check "bad slam setting exits 2" run 2 slam --sequence "$tmp/seq" --set slam.orb.levels=0 --out "$tmp/o5"
check "bad slam setting named" contains "orb.levels"
cp -r "$tmp/seq" "$tmp/badlight"
sed -i '3s/,[^,]*$/,bright/' "$tmp/badlight/lighting.csv"
check "corrupt lighting.csv exits 2" run 2 slam --sequence "$tmp/badlight" --out "$tmp/o6"
check "corrupt lighting.csv named with its line and field" contains "lighting.csv:3"
check "corrupt lighting.csv field named" contains "glint_fraction"
check "no partial output after a corrupt lighting.csv" test ! -e "$tmp/o6"
cp -r "$tmp/seq" "$tmp/badgnss"
sed -i '4s/^\([0-9]*\),[^,]*,/\1,95.5,/' "$tmp/badgnss/gnss.csv"
check "corrupt gnss.csv exits 2" run 2 slam --sequence "$tmp/badgnss" --out "$tmp/o7"
check "corrupt gnss.csv named with its line and field" contains "gnss.csv:4"
check "corrupt gnss.csv field named" contains "latitude_deg"
check "no partial output after a corrupt gnss.csv" test ! -e "$tmp/o7"

finish
