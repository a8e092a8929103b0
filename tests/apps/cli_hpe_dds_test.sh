#!/usr/bin/env bash
# The camera nodes and the master as separate processes over DDS (Cyclone, loopback only): four
# recorded cameras replayed at 10 fps; one killed in the middle of the run and started again
# later; the master must carry on with the others, say which camera it lost, take it in again,
# and triangulate both people in every frame set. And the bad cases: a camera the master's
# calibration lacks, a camera with no master, a master with no camera, a camera not in its
# calibration, a camera whose network file is missing or not a network. And a camera that stalls
# and wakes: lost, back, its backlog dropped as too late. Each case its own DDS domain, so that tests running at once do not meet.
# Usage: cli_hpe_dds_test.sh path/to/mcpl source_dir outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
/usr/bin/python3 "$src/tests/apps/hpe_synthetic_rig.py" "$out" 60
mkdir -p "$out/late"
for f in $(seq 40 59); do cp "$out/detections/c2_$f.json" "$out/late/"; done
base=$(( ($$ % 35) * 6 + 20 ))   # six domains per run, 20..229
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; }
trap cleanup EXIT

# 1. A camera killed once it has sent 10 frames, and started again (with its frames from 40 on)
# once the master says it lost it: at 10 fps the others are then still before frame 40, however
# slow the build (the sanitizer trees) makes the start.
d=$base
"$mcpl" hpe master --out "$out/people.jsonl" --report "$out/report.json" --domain $d --expect 4 --lost-after 0.5 --fps 20 >"$out/master.log" 2>&1 &
master=$!
pids+=($master)
for c in c0 c1 c3; do
  "$mcpl" hpe camera --name $c --calibration "$out/calibration.json" --detections "$out/detections" --domain $d --pace 10 --quiet >"$out/cam_$c.log" 2>&1 &
  pids+=($!)
done
"$mcpl" hpe camera --name c2 --calibration "$out/calibration.json" --detections "$out/detections" --domain $d --pace 10 >"$out/cam_c2.log" 2>&1 &
victim=$!
pids+=($victim)
# waits up to 30 s for a line in a file
wait_for() { for _ in $(seq 300); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1; }
wait_for "$out/cam_c2.log" "c2: 10 frames" || bad "camera c2 never reached 10 frames"
kill -9 "$victim"
wait_for "$out/master.log" "camera c2 lost" || bad "the master never said it lost c2"
"$mcpl" hpe camera --name c2 --calibration "$out/calibration.json" --detections "$out/late" --domain $d --pace 10 --quiet >"$out/cam_c2_again.log" 2>&1 &
pids+=($!)
if wait $master; then ok "master ended"; else bad "master exit $?"; sed 's/^/    /' "$out/master.log" | head -20; fi
if grep -q "camera c2 lost" "$out/master.log" && grep -q "camera c2 is back" "$out/master.log"; then ok "master says c2 was lost and is back"; else bad "master log"; sed 's/^/    /' "$out/master.log"; fi
if /usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
sets = [json.loads(l) for l in open(out + "/people.jsonl")]
rep = json.load(open(out + "/report.json"))
assert len(sets) == 60, len(sets)
for s in sets:
    assert len(s["people"]) == 2, s["frame"]
    assert all(j is not None for p in s["people"] for j in p["joints"]), s["frame"]
without = [s["frame"] for s in sets if "c2" not in s["cameras_used"]]
assert without, "every set had c2"
assert [s["frame"] for s in sets] == list(range(60)), [s["frame"] for s in sets]
assert all("c2" in s["cameras_used"] for s in sets if s["frame"] >= 45), [s["cameras_used"] for s in sets[45:]]
assert all(len(s["cameras_used"]) >= 3 for s in sets)
what = [(e["camera"], e["what"]) for e in rep["events"]]
assert ("c2", "lost") in what and ("c2", "back") in what, what
assert rep["views"]["c2"] < 60 and rep["views"]["c0"] == 60, rep["views"]
print("sets without c2:", len(without))
PY
then ok "60 sets, both people in each, c2 missing in the gap and back after it"; else bad "master output"; fi

# 2. A camera that stalls (stopped, then continued): lost, then back; the backlog it sends on
# waking is too late for its sets and is dropped and counted; the sets stay in order.
d=$((base + 5))
"$mcpl" hpe master --out "$out/people_stall.jsonl" --report "$out/report_stall.json" --domain $d --expect 2 --lost-after 0.5 --fps 20 >"$out/master_stall.log" 2>&1 &
master=$!
pids+=($master)
"$mcpl" hpe camera --name c0 --calibration "$out/calibration.json" --detections "$out/detections" --domain $d --pace 10 --quiet >"$out/stall_c0.log" 2>&1 &
pids+=($!)
"$mcpl" hpe camera --name c1 --calibration "$out/calibration.json" --detections "$out/detections" --domain $d --pace 10 >"$out/stall_c1.log" 2>&1 &
sleeper=$!
pids+=($sleeper)
wait_for "$out/stall_c1.log" "c1: 10 frames" || bad "camera c1 never reached 10 frames"
kill -STOP "$sleeper"
wait_for "$out/master_stall.log" "camera c1 lost" || bad "the master never said it lost the stalled c1"
kill -CONT "$sleeper"
if wait $master; then ok "master ended after the stall"; else bad "master exit $?"; fi
if /usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
sets = [json.loads(l) for l in open(out + "/people_stall.jsonl")]
rep = json.load(open(out + "/report_stall.json"))
frames = [s["frame"] for s in sets]
assert frames == sorted(frames) and len(set(frames)) == len(frames), frames
assert len(sets) == 60, len(sets)
what = [(e["camera"], e["what"]) for e in rep["events"]]
assert ("c1", "lost") in what and ("c1", "back") in what, what
assert rep["late"].get("c1", 0) > 0, rep["late"]
assert "c1" in sets[-1]["cameras_used"], sets[-1]
print("late views of c1:", rep["late"]["c1"])
PY
then ok "the stalled camera's backlog dropped, the sets in order, the camera back"; else bad "stall output"; fi

# 3. A camera the master's calibration does not have: rejected and counted, the others used.
d=$((base + 1))
"$mcpl" hpe master --calibration "$out/calibration.json" --cameras c0,c1 --out "$out/people2.jsonl" --domain $d --expect 2 --lost-after 0.5 >"$out/master2.log" 2>&1 &
master=$!
pids+=($master)
for c in c0 c1 c3; do
  "$mcpl" hpe camera --name $c --calibration "$out/calibration.json" --detections "$out/detections" --domain $d --pace 40 --quiet --wait 5 >"$out/cam2_$c.log" 2>&1 &
  pids+=($!)
done
wait $master
check unknown_camera_counted 0 "1 unknown cameras rejected" -- cat "$out/master2.log"
check unknown_camera_named 0 "camera c3: not in the master's calibration" -- cat "$out/master2.log"

# 4. The bad cases.
check camera_without_master 1 "no master listened on DDS domain $((base + 2)) within 1 s" -- "$mcpl" hpe camera --name c0 --calibration "$out/calibration.json" --detections "$out/detections" --domain $((base + 2)) --wait 1 --quiet
check master_without_camera 1 "no camera on DDS domain $((base + 3)) within 1 s" -- "$mcpl" hpe master --out "$out/none.jsonl" --domain $((base + 3)) --wait 1
check camera_not_calibrated 1 "camera 'c9' is not in" -- "$mcpl" hpe camera --name c9 --calibration "$out/calibration.json" --detections "$out/detections" --domain $((base + 4)) --wait 1
# A camera whose networks do not load stops before it joins, naming the file.
mkdir -p "$out/bad_models"
echo "not a network" > "$out/bad_models/centernet-512.onnx"
check camera_wrong_size 1 "frame 0 of /usr/share/doc/opencv-doc/examples/data/vtest.avi is 768 x 576 pixels, camera 'c0' is calibrated at 1920 x 1080" -- "$mcpl" hpe camera --name c0 --calibration "$out/calibration.json" --images /usr/share/doc/opencv-doc/examples/data/vtest.avi --no-dds --frames 2 --pose-every 2
check camera_model_missing 1 "centernet-512.onnx" -- env MCPL_MODELS_DIR="$out/no_models" "$mcpl" hpe camera --name c0 --calibration "$out/calibration.json" --images /usr/share/doc/opencv-doc/examples/data --no-dds --frames 1
check camera_model_corrupt 1 "bad_models/centernet-512.onnx" -- env MCPL_MODELS_DIR="$out/bad_models" "$mcpl" hpe camera --name c0 --calibration "$out/calibration.json" --images /usr/share/doc/opencv-doc/examples/data --no-dds --frames 1
finish
