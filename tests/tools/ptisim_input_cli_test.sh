#!/usr/bin/env bash
# Hostile input to the ptisim command line (issue 23): special files, broken
# timestamps, wrong frames, unimplemented cameras, glTF files that overflow
# the stack or reach outside their folder, and sizes beyond what the outputs
# hold. Each is refused with exit code 2 naming file, line or field and the
# limit, in seconds: a hang is stopped by `timeout` and fails the check.
# Usage: ptisim_input_cli_test.sh PATH_TO_PTISIM
set -u
source "$(dirname "$0")/cli_test_lib.sh"
ptisim="$tmp/ptisim"
printf '#!/usr/bin/env bash\nexec timeout 60 %q "$@"\n' "$1" >"$ptisim"
chmod +x "$ptisim"

# Two tiny sequences, one in each layout.
flight=(--size 160x120 --set plan.duration_s=20 --quiet)
check "render TUM" run 0 render "${flight[@]}" --frames 6 --format tum --out "$tmp/tum"
check "render EuRoC" run 0 render "${flight[@]}" --frames 40 --format euroc --out "$tmp/euroc"
frame2=$(sed -n 5p "$tmp/tum/rgb.txt" | cut -d' ' -f2)  # the second frame's image

# has TEXT: the output contains TEXT, taken literally (contains takes a regex).
has() { contains "$(printf '%s' "$1" | sed 's/[][\.*^$]/\\&/g')"; }
# slam_refused NAME FOLDER MESSAGE...: exit 2, every MESSAGE in the output, no output folder.
slam_refused() {
  local name="$1" folder="$2"; shift 2
  rm -rf "$tmp/refused"
  check "$name exits 2" run 2 slam --sequence "$folder" --out "$tmp/refused"
  for m in "$@"; do check "$name names '$m'" has "$m"; done
  check "$name wrote nothing" test ! -e "$tmp/refused"
}
# variant NAME LAYOUT: a fresh copy of the sequence in $tmp/NAME.
variant() { rm -rf "$tmp/$1"; cp -r "$tmp/$2" "$tmp/$1"; }

# A FIFO (or a folder) where a sequence file should be hung in open().
variant fifo_index tum && rm "$tmp/fifo_index/rgb.txt" && mkfifo "$tmp/fifo_index/rgb.txt"
slam_refused "FIFO rgb.txt" "$tmp/fifo_index" "rgb.txt" "a FIFO"
variant fifo_image tum && rm "$tmp/fifo_image/$frame2" && mkfifo "$tmp/fifo_image/$frame2"
slam_refused "FIFO image" "$tmp/fifo_image" "rgb.txt:5: field 'frame'" "$frame2" "a FIFO"
variant fifo_camera tum && rm "$tmp/fifo_camera/camera.yaml" && mkfifo "$tmp/fifo_camera/camera.yaml"
slam_refused "FIFO camera.yaml" "$tmp/fifo_camera" "camera.yaml" "a FIFO"
variant fifo_gt tum && rm "$tmp/fifo_gt/groundtruth.txt" && mkfifo "$tmp/fifo_gt/groundtruth.txt"
slam_refused "FIFO groundtruth.txt" "$tmp/fifo_gt" "groundtruth.txt" "a FIFO"
variant fifo_sensor euroc && rm "$tmp/fifo_sensor/camera.yaml" "$tmp/fifo_sensor/mav0/cam0/sensor.yaml"
mkfifo "$tmp/fifo_sensor/mav0/cam0/sensor.yaml"
slam_refused "FIFO sensor.yaml" "$tmp/fifo_sensor" "sensor.yaml" "a FIFO"
variant fifo_euroc_gt euroc
gt="$tmp/fifo_euroc_gt/mav0/state_groundtruth_estimate0/data.csv"
rm "$gt" && mkfifo "$gt"
slam_refused "FIFO EuRoC ground truth" "$tmp/fifo_euroc_gt" "state_groundtruth_estimate0/data.csv" "a FIFO"
variant folder_image tum && rm "$tmp/folder_image/$frame2" && mkdir "$tmp/folder_image/$frame2"
slam_refused "folder as image" "$tmp/folder_image" "rgb.txt:5" "$frame2" "a folder"

# Timestamps: repeated, out of int64 nanoseconds, 23 EuRoC digits.
variant dup tum && sed -i '5s/^[^ ]*/0.000000000/' "$tmp/dup/rgb.txt"
slam_refused "repeated timestamp" "$tmp/dup" "rgb.txt:5" "strictly increasing"
variant huge_t tum && sed -i '5s/^[^ ]*/1e300/' "$tmp/huge_t/rgb.txt"
slam_refused "1e300 s" "$tmp/huge_t" "rgb.txt:5" "int64"
variant digits euroc && sed -i '3s/^[0-9]*/12345678901234567890123/' "$tmp/digits/mav0/cam0/data.csv"
slam_refused "23-digit EuRoC stamp" "$tmp/digits" "data.csv:3" "int64"

# Frames of another size or depth than the camera, read header first.
variant small tum && check "snapshot 80x60" run 0 snapshot --from "3 0 1.5" --look-at "0 0 1" --size 80x60 --out "$tmp/snap"
cp "$tmp/snap/rgb.png" "$tmp/small/$frame2"
slam_refused "80x60 frame" "$tmp/small" "rgb.txt:5" "$frame2" "is 80x60 8-bit" "expected 160x120 8-bit"
variant deep tum && cp "$tmp/tum/depth/$(basename "$frame2")" "$tmp/deep/$frame2"
slam_refused "16-bit frame" "$tmp/deep" "rgb.txt:5" "$frame2" "is 160x120 16-bit"
# A PNG header claiming 20000x20000 (no pixels): refused before 400 MB are allocated.
variant huge tum
printf '\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x4e\x20\x00\x00\x4e\x20\x08\x00\x00\x00\x00\xc6\x1b\x19\xe5\x00\x00\x00\x0b\x49\x44\x41\x54\x78\x9c\x63\x60\x80\x00\x00\x00\x08\x00\x01\xb7\x58\x73\x95\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82' >"$tmp/huge/$frame2"
slam_refused "20000x20000 frame" "$tmp/huge" "rgb.txt:5" "$frame2" "is 20000x20000" "expected 160x120"

# Camera models other than pinhole with radial-tangential distortion.
variant fisheye tum && sed -i 's/"PinHole"/"KannalaBrandt8"/' "$tmp/fisheye/camera.yaml"
slam_refused "KannalaBrandt8 camera.yaml" "$tmp/fisheye" "camera.yaml:7" "Camera.type" "not implemented"
variant fisheye_euroc euroc && rm "$tmp/fisheye_euroc/camera.yaml"
sed -i 's/camera_model: pinhole/camera_model: fisheye/' "$tmp/fisheye_euroc/mav0/cam0/sensor.yaml"
slam_refused "fisheye sensor.yaml" "$tmp/fisheye_euroc" "sensor.yaml:12" "camera_model" "'fisheye' is not implemented"

# EuRoC ground truth: evaluated like TUM's, malformed lines named.
rm -rf "$tmp/slam_euroc"
check "slam on a EuRoC-only sequence" run 0 slam --sequence "$tmp/euroc" --out "$tmp/slam_euroc"
check "EuRoC slam prints the ATE table" contains "ours resultant"
check "EuRoC report has ate.sim3.rmse_m" grep -q '"rmse_m"' "$tmp/slam_euroc/report.json"
check "EuRoC report has a verdict" grep -q '"success"' "$tmp/slam_euroc/report.json"
variant bad_gt euroc
sed -i '3s/,[^,]*,/,oops,/' "$tmp/bad_gt/mav0/state_groundtruth_estimate0/data.csv"
slam_refused "malformed EuRoC ground truth" "$tmp/bad_gt" "state_groundtruth_estimate0/data.csv:3" "oops"

# glTF models in a scene: nesting that overflowed tinygltf's stack, URIs out
# of the model's folder, a FIFO buffer, huge textures, ids past 16 bits.
mkdir -p "$tmp/models/m"
printf '\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0' >"$tmp/models/m/tri.bin"
gltf() {  # gltf NAME BUFFER_URI NODE_EXTRAS [IMAGES]: m/NAME.gltf drawing one triangle
  printf '{"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "extras": %s}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}], "buffers": [{"uri": "%s", "byteLength": 36}]%s}' \
    "$3" "$2" "${4:+, \"images\": $4}" >"$tmp/models/m/$1.gltf"
  printf 'name: m\ntower:\n  body_height_m: 2.0\n  crossarms:\n    - {height_m: 1.8, span_m: 0.9}\nmodels:\n  - {path: m/%s.gltf}\n' \
    "$1" >"$tmp/models/$1.yaml"
}
# export_refused NAME MESSAGE...: export-gltf of the scene NAME.yaml exits 2 naming the model and MESSAGEs.
export_refused() {
  local name="$1"; shift
  check "$name exits 2" run 2 export-gltf --scene "$tmp/models/$name.yaml" --out "$tmp/models/$name.glb"
  for m in "$name.gltf" "$@"; do check "$name names '$m'" has "$m"; done
  check "$name wrote nothing" test ! -e "$tmp/models/$name.glb"
}
gltf good tri.bin '{}'
check "a model next to its buffer imports" run 0 export-gltf --scene "$tmp/models/good.yaml" --out "$tmp/models/good.glb"
gltf deep tri.bin "$(printf '[%.0s' $(seq 30000))$(printf ']%.0s' $(seq 30000))"
export_refused deep "nest deeper than 256 levels"
gltf escape ../../../../../../../../etc/passwd '{}'
export_refused escape "buffers[0].uri" "outside the model's folder"
gltf absolute "$tmp/models/m/tri.bin" '{}'
export_refused absolute "buffers[0].uri" "absolute path"
mkfifo "$tmp/models/m/fifo.bin"
gltf fifo fifo.bin '{}'
export_refused fifo "buffers[0].uri" "fifo.bin: is a FIFO"
cp "$tmp/huge/$frame2" "$tmp/models/m/huge.png"
gltf texture tri.bin '{}' '[{"uri": "huge.png"}]'
export_refused texture "images[0]" "20000x20000 pixels" "at most 8192"
gltf ids tri.bin '{"ptisim_instance": 70000}'
export_refused ids "nodes[0].extras.ptisim_instance" "65535"

# Counts and sizes beyond what the outputs hold or memory allows.
awk 'BEGIN { print "name: crowd\ntower:\n  body_height_m: 2.0\nstands:";
             for (i = 0; i < 600000; i++) print "  - {name: s}" }' >"$tmp/crowd.yaml"
check "600,000 stands exit 2" run 2 export-gltf --scene "$tmp/crowd.yaml" --out "$tmp/crowd.glb"
check "600,000 stands named with the limit" has "crowd.yaml:5: field 'stands': 600000 entries; at most 1000"
check "16384x16384 exits 2" run 2 snapshot --from "3 0 1.5" --look-at "0 0 1" --size 16384x16384 --out "$tmp/big"
check "16384x16384 names --size and the need" has "--size: 16384x16384 would need about 28.0 GiB"
check "16384x16384 names the limit" contains "the limit is 4 GiB"
check "16384x16384 wrote nothing" test ! -e "$tmp/big"

finish
