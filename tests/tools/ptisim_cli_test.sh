#!/usr/bin/env bash
# End-to-end checks of the ptisim command line: help, bad input (exit code 2
# with file, line and field named, no partial output), output safety.
# Usage: ptisim_cli_test.sh PATH_TO_PTISIM
set -u
ptisim="$1"
source "$(dirname "$0")/cli_test_lib.sh"

# Help for the tool and every subcommand.
check "help" run 0 --help
for cmd in snapshot views export-gltf objects render; do
  check "help $cmd" run 0 "$cmd" --help
  check "help $cmd mentions --out" contains "--out"
done

# Every long command can be kept quiet (its progress line shows on terminals only).
for cmd in render run bench slam "vocab train" sweep stress campaign; do
  check "help $cmd" run 0 $cmd --help
  check "$cmd has --quiet" contains "--quiet"
done

# docs/cli.md is generated from the flag definitions and must be current.
check "docs cli" run 0 docs cli
check "docs/cli.md is current (regenerate: ptisim docs cli > docs/cli.md)" same "$tmp/out" docs/cli.md
# So are docs/configuration.md and scenes/slam/pti_slam.yaml, from the readers.
check "docs config" run 0 docs config
check "docs/configuration.md is current (regenerate: ptisim docs config > docs/configuration.md)" \
  same "$tmp/out" docs/configuration.md
check "docs slam-yaml" run 0 docs slam-yaml
check "scenes/slam/pti_slam.yaml is current (regenerate: ptisim docs slam-yaml > scenes/slam/pti_slam.yaml)" \
  same "$tmp/out" scenes/slam/pti_slam.yaml

# A malformed scene: file, line and field named, exit 2, nothing written.
printf 'name: bad\ntower:\n  body_height_m: 2.0\n  panels: lots\n' >"$tmp/bad.yaml"
check "malformed scene exits 2" run 2 snapshot --scene "$tmp/bad.yaml" --from "3 0 1.5" --look-at "0 0 1" --out "$tmp/o1"
check "malformed scene names file:line" contains "bad.yaml:4"
check "malformed scene names field" contains "tower.panels"
check "no partial output" test ! -e "$tmp/o1"

printf 'tower: {body_height_m: 2.0\n' >"$tmp/syntax.yaml"
check "YAML syntax error exits 2" run 2 export-gltf --scene "$tmp/syntax.yaml" --out "$tmp/x.glb"
check "YAML syntax error names file" contains "syntax.yaml"

check "missing scene exits 2" run 2 export-gltf --scene "$tmp/none.yaml" --out "$tmp/x.glb"
check "bad option exits 2" run 2 snapshot --size 640by480 --from "3 0 1.5" --look-at "0 0 1" --out "$tmp/o2"
check "bad option named" contains "--size"
check "unknown flag exits 2" run 2 snapshot --frobnicate
check "bad --set exits 2" run 2 snapshot --set scene.tower.panels=0 --from "3 0 1.5" --look-at "0 0 1" --out "$tmp/o3"
check "bad --set names field" contains "tower.panels"

# Output safety: a non-empty folder is refused without --force.
mkdir -p "$tmp/busy" && echo keep >"$tmp/busy/file.txt"
check "non-empty output refused" run 2 snapshot --from "3 0 1.5" --look-at "0 0 1" --size 64x48 --out "$tmp/busy"
check "user file kept" test -f "$tmp/busy/file.txt"

# A real snapshot writes every layer.
check "snapshot runs" run 0 snapshot --from "3 0 1.5" --look-at "0 0 1" --size 80x60 --out "$tmp/snap"
for f in rgb.png gray.png depth.exr depth.png instance.png class.png saturated.png glint.png camera.yaml pose.txt; do
  check "snapshot wrote $f" test -s "$tmp/snap/$f"
done
check "no staging folder left" bash -c "! ls -a '$tmp' | grep -q partial"
check "forced snapshot replaces" run 0 snapshot --camera "3 0 1.5 180 -10 0" --size 80x60 --out "$tmp/snap" --force

check "export-gltf runs" run 0 export-gltf --out "$tmp/scene.glb"
check "glb written" test -s "$tmp/scene.glb"
check "existing glb refused" run 2 export-gltf --out "$tmp/scene.glb"

check "objects CSV" run 0 objects --out "$tmp/objects.csv"
check "objects CSV has the insulators" bash -c "[ \$(grep -c ',insulator,' '$tmp/objects.csv') -eq 7 ]"

# A short sequence in both layouts, twice with the same seed: identical bytes.
check "render runs" run 0 render --frames 6 --size 160x120 --out "$tmp/seq_a"
for f in rgb.txt depth.txt groundtruth.txt camera.yaml objects.csv survey.csv lighting.csv \
    manifest.json mav0/cam0/data.csv mav0/cam0/sensor.yaml mav0/state_groundtruth_estimate0/data.csv \
    camera_orbslam3.yaml timestamps.txt masks.txt segmentation.txt colmap/cameras.txt \
    colmap/images.txt mav0/imu0/data.csv mav0/imu0/sensor.yaml imu.yaml gnss.csv; do
  check "render wrote $f" test -s "$tmp/seq_a/$f"
done
check "render wrote 6 TUM frames" bash -c "[ \$(ls '$tmp/seq_a/rgb' | wc -l) -eq 6 ]"
check "render wrote 6 segmentation masks" bash -c "[ \$(ls '$tmp/seq_a/segmentation' | wc -l) -eq 6 ]"
check "render again" run 0 render --frames 6 --size 160x120 --out "$tmp/seq_b"
check "same seed, same bytes" diff -r -x manifest.json "$tmp/seq_a" "$tmp/seq_b"
check "other seed differs" run 0 render --frames 2 --size 160x120 --seed 2 --out "$tmp/seq_c"
check "other seed, other image" bash -c "test -e '$tmp/seq_c/rgb/000000.050000.png' && ! cmp -s '$tmp/seq_a/rgb/000000.050000.png' '$tmp/seq_c/rgb/000000.050000.png'"
check "other seed, other IMU noise" bash -c "[ \"\$(sed -n 3p '$tmp/seq_a/mav0/imu0/data.csv')\" != \"\$(sed -n 3p '$tmp/seq_c/mav0/imu0/data.csv')\" ]"
check "render without IMU" run 0 render --frames 2 --size 160x120 --imu-rate-hz 0 --out "$tmp/seq_noimu"
check "the old name --imu-rate still works" run 0 render --frames 2 --size 160x120 --imu-rate 0 --hfov 70 --out "$tmp/seq_noimu_old"
check "the old names take effect: no IMU" test ! -e "$tmp/seq_noimu_old/mav0/imu0"
check "the old names take effect: another focal length" bash -c "! cmp -s '$tmp/seq_noimu/camera.yaml' '$tmp/seq_noimu_old/camera.yaml'"
check "no IMU, no imu0" test ! -e "$tmp/seq_noimu/mav0/imu0"
check "bad IMU noise exits 2" run 2 render --frames 2 --imu-noise consumer --out "$tmp/seq_badimu"
check "bad IMU noise named" contains "--imu-noise"
check "bad IMU noise wrote nothing" test ! -e "$tmp/seq_badimu"
check "no GNSS, no gnss.csv" bash -c "'$ptisim' render --frames 2 --size 160x120 --gnss none --out '$tmp/seq_nognss' >/dev/null 2>&1 && test ! -e '$tmp/seq_nognss/gnss.csv'"
check "bad GNSS profile exits 2" run 2 render --frames 2 --gnss gps --out "$tmp/seq_badgnss"
check "bad GNSS profile named" contains "--gnss"
# A ROS 1 bag as `rosbag info` (Debian's python3-rosbag) lists it.
check "render a bag" run 0 render --frames 8 --size 160x120 --format rosbag --out "$tmp/seq_bag"
check "rosbag info reads it" bash -c "rosbag info --freq '$tmp/seq_bag/sequence.bag' >'$tmp/bag_info.txt' 2>&1"
check "bag: 8 images at 20 Hz" grep -Eq "/cam0/image_raw +8 msgs @ +20.0 Hz : sensor_msgs/Image" "$tmp/bag_info.txt"
check "bag: camera info" grep -Eq "/cam0/camera_info +8 msgs @ +20.0 Hz : sensor_msgs/CameraInfo" "$tmp/bag_info.txt"
# 0 to 0.40 s: one frame period past the last frame (0.35 s).
check "bag: IMU at 200 Hz" grep -Eq "/imu0 +81 msgs @ +200.0 Hz : sensor_msgs/Imu" "$tmp/bag_info.txt"
check "bag: GNSS at 5 Hz" grep -Eq "/gnss +2 msgs @ +5.0 Hz : sensor_msgs/NavSatFix" "$tmp/bag_info.txt"
check "bag: true poses and tf" grep -Eq "/groundtruth/pose +8 msgs" "$tmp/bag_info.txt"
check "bag: tf" grep -Eq "/tf +8 msgs @ +20.0 Hz : tf2_msgs/TFMessage" "$tmp/bag_info.txt"
check "bad --format exits 2" run 2 render --frames 2 --format tum,ros --out "$tmp/seq_badfmt"
check "bad --format named" contains "--format"
printf 'type: circumvolant\nradius_m: -2\n' >"$tmp/plan.yaml"
check "bad plan exits 2" run 2 render --plan "$tmp/plan.yaml" --frames 2 --out "$tmp/seq_d"
check "bad plan named" contains "plan.yaml:2"
check "bad plan wrote nothing" test ! -e "$tmp/seq_d"
check "bad lighting exits 2" run 2 render --set lighting.profile=sunny --frames 2 --out "$tmp/seq_e"
check "bad lighting named" contains "profile"

# Trajectory evaluation: a similar copy of a circle is exact after sim3.
awk 'BEGIN { for (i = 0; i < 40; i++) { a = i / 40 * 6.2832;
  printf "%.6f %.6f %.6f %.6f 0 0 0 1\n", i * 0.05, 2 * cos(a), 2 * sin(a), 1 + i / 80 } }' >"$tmp/truth.txt"
awk '{ printf "%s %.6f %.6f %.6f 0 0 0 1\n", $1, 0.5 * $2 + 3, 0.5 * $3 - 1, 0.5 * $4 }' "$tmp/truth.txt" >"$tmp/est.txt"
awk '{ printf "%.6f %s %s %s 0 0 0 1\n", $1 + 1000, $2, $3, $4 }' "$tmp/truth.txt" >"$tmp/late.txt"
check "help eval" run 0 eval --help
check "help eval mentions --estimate" contains "--estimate"
check "eval runs" run 0 eval --estimate "$tmp/est.txt" --truth "$tmp/truth.txt"
check "eval prints RMSE" contains "RMSE"
check "eval prints the paper's rows" contains "paper PTI-SLAM resultant"
check "eval sim3 is exact" contains "ours resultant *0.0000"
check "eval writes JSON" run 0 eval --estimate "$tmp/est.txt" --truth "$tmp/truth.txt" --align se3 --json "$tmp/ate.json"
check "eval JSON has ate.se3.rmse_m" bash -c "grep -q '\"se3\"' '$tmp/ate.json' && grep -q '\"rmse_m\"' '$tmp/ate.json'"
check "eval refuses to overwrite JSON" run 2 eval --estimate "$tmp/est.txt" --truth "$tmp/truth.txt" --json "$tmp/ate.json"
check "eval overwrite names --force" contains "--force"
check "eval --force overwrites" run 0 eval --estimate "$tmp/est.txt" --truth "$tmp/truth.txt" --json "$tmp/ate.json" --force
printf '0.0 1 2 3 0 0 0 1\n0.05 1 2 oops 0 0 0 1\n' >"$tmp/bad_traj.txt"
check "eval bad file exits 2" run 2 eval --estimate "$tmp/bad_traj.txt" --truth "$tmp/truth.txt"
check "eval bad file named with line" contains "bad_traj.txt:2"
check "eval missing file exits 2" run 2 eval --estimate "$tmp/none.txt" --truth "$tmp/truth.txt"
check "eval missing file named" contains "none.txt"
check "eval bad --align exits 2" run 2 eval --estimate "$tmp/est.txt" --truth "$tmp/truth.txt" --align sim4
check "eval bad --align named" contains "--align"
check "eval --help" run 0 eval --help
check "eval --help lists the alignments" contains "{none,se3,sim3}"
check "run --help" run 0 run --help
check "run --help lists the modes" contains "{lockstep,realtime}"
check "run --help lists the segmenters" contains "{perfect,segnet-paper,noisy,poor}"
check "run --help lists the GNSS profiles" contains "{rtk,civilian,none}"
check "campaign --help lists the modes" run 0 campaign --help
check "campaign --help lists them" contains "{lockstep,realtime}"
check "bad campaign --segmenter exits 2" run 2 campaign --count 1 --segmenter best --out "$tmp/camp_bad"
check "bad campaign --segmenter named" contains "--segmenter"
check "eval no overlap exits 2" run 2 eval --estimate "$tmp/late.txt" --truth "$tmp/truth.txt"
check "eval no overlap gives both ranges" contains "1000.000-1001.950 s"

# Vocabulary: a tiny tree trained on the rendered frames, described, and refused inputs.
check "help vocab train" run 0 vocab train --help
check "help vocab train mentions --depth" contains "--depth"
check "vocab train runs" run 0 vocab train "$tmp/seq_a/rgb" --branching 4 --depth 2 --out "$tmp/voc.bin"
check "vocab train reports words" contains "words (branching 4, depth 2"
check "vocab info runs" run 0 vocab info "$tmp/voc.bin"
check "vocab info gives the depth" contains "depth  *2"
check "vocab existing file refused" run 2 vocab train "$tmp/seq_a/rgb" --depth 2 --out "$tmp/voc.bin"
check "vocab refusal names --force" contains "--force"
check "vocab --force replaces" run 0 vocab train "$tmp/seq_a/rgb" --branching 3 --depth 2 --out "$tmp/voc.bin" --force
check "vocab depth maps refused" run 2 vocab train "$tmp/seq_a/depth" --out "$tmp/voc_depth.bin"
check "vocab depth maps named" contains "8-bit"
check "vocab refusal wrote nothing" test ! -e "$tmp/voc_depth.bin"
check "vocab missing folder exits 2" run 2 vocab train "$tmp/no_images" --out "$tmp/voc2.bin"
check "vocab missing folder named" contains "no_images"
check "vocab info of a non-vocabulary exits 2" run 2 vocab info "$tmp/seq_a/rgb.txt"
check "vocab info names file and field" contains "rgb.txt: field 'magic'"
# DBoW2 text for ORB-SLAM: header "k L  scoring weighting", then a line per node.
check "vocab export dbow2" run 0 vocab export "$tmp/voc.bin" --format dbow2 --out "$tmp/voc.txt"
check "vocab export header" test "$(head -1 "$tmp/voc.txt")" = "3 2  0 0"
check "vocab export a line per node" test "$(wc -l <"$tmp/voc.txt")" -eq 13
check "vocab export existing file refused" run 2 vocab export "$tmp/voc.bin" --out "$tmp/voc.txt"
check "vocab export unknown format exits 2" run 2 vocab export "$tmp/voc.bin" --format fbow --out "$tmp/voc_f.txt"
check "vocab export unknown format named" contains "--format"
check "vocab export refusal wrote nothing" test ! -e "$tmp/voc_f.txt"

finish
