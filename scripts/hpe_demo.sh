#!/usr/bin/env bash
# The third paper's system on the real CMU Panoptic demo frames: one camera process per camera
# (person detector and MoveNet lightning on its images) and the master, separate processes over
# Cyclone DDS on loopback; the master writes a JSON line per frame set (the 3D skeletons) and
# mcpl hpe show the people reprojected into two of the cameras.
#   scripts/hpe_demo.sh OUTDIR [PANOPTIC_DEMO_DIR]   (default: ../shared/data/panoptic/demo)
# Run by scripts/demo.sh after the build. Skipped, with a message, when the frames are absent.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/hpe_demo.sh OUTDIR [PANOPTIC_DEMO_DIR]}
demo=${2:-../shared/data/panoptic/demo}
mcpl=build/apps/mcpl
if [ ! -f "$demo/camera_parameters.json" ]; then
  echo "hpe demo: skipped: no CMU Panoptic demo frames at $demo (camera_parameters.json and a folder per camera)"
  exit 0
fi
mkdir -p "$out"
domain=${MCPL_DDS_DOMAIN:-42}
calib="$demo/camera_parameters.json"
cams=()
for d in "$demo"/*/; do cams+=("$(basename "$d")"); done
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done' EXIT
"$mcpl" hpe master --calibration "$calib" --out "$out/people.jsonl" --report "$out/report.json" --domain "$domain" \
  --expect "${#cams[@]}" --lost-after 30 --fps 29.97 --quiet &
master=$!
pids+=("$master")
for c in "${cams[@]}"; do
  "$mcpl" hpe camera --name "$c" --calibration "$calib" --images "$demo/$c" --domain "$domain" --detect-every 1 \
    --pose-copies 1 --threads 1 --fps 29.97 --out "$out/detections" --quiet >"$out/camera_$c.log" 2>&1 &
  pids+=("$!")
done
# A camera that fails says why (its log) and stops the demo; the master is then stopped too.
for i in "${!cams[@]}"; do
  if ! wait "${pids[$((i + 1))]}"; then
    echo "hpe demo: camera ${cams[$i]} failed:" >&2
    cat "$out/camera_${cams[$i]}.log" >&2
    exit 1
  fi
done
wait "$master"
pids=()
cat "$out"/camera_*.log
"$mcpl" hpe show --calibration "$calib" --people "$out/people.jsonl" --images "$demo" --show "${cams[0]},${cams[2]:-${cams[1]}}" \
  --detections "$out/detections" --out "$out/pictures"
/usr/bin/python3 - "$out/people.jsonl" <<'PY'
import json, sys
sets = [json.loads(l) for l in open(sys.argv[1])]
print("hpe demo: %d frame sets, people per set %s, from cameras %s" % (len(sets), [len(s["people"]) for s in sets], sorted({c for s in sets for c in s["cameras_used"]})))
PY
