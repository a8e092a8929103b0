#!/usr/bin/env bash
# End-to-end checks of mcpl hpe triangulate: a calibration in the seed's format and recorded
# detections of two people by four cameras (made here by a pinhole projection), the 3D joints
# found, a stale view and a stamp going back in time counted; and the bad inputs: a camera the
# calibration lacks, an R that is not a rotation, a detection that is not one, a missing folder.
# And hpe detect on a real photograph (opencv-doc's messi5.jpg) as one camera's image, and hpe
# show drawing the people over two cameras' frames.
# Usage: cli_hpe_test.sh path/to/mcpl source_dir outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
d="$out/detections"
mkdir -p "$d"
/usr/bin/python3 - "$out" "$src/tests/apps" <<'PY'
import json, sys
out = sys.argv[1]
sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, sys.argv[2])
from hpe_synthetic_rig import keypoints, person, ring_calibration
cams = ring_calibration()
json.dump(cams, open(out + "/calibration.json", "w"))
bad = json.loads(json.dumps(cams)); bad["c2"]["extrinsic"][0][0] = 2.0
json.dump(bad, open(out + "/bad_calibration.json", "w"))
people = [person(-400, 100), person(500, -200)]
json.dump(people, open(out + "/truth.json", "w"))
for f in range(3):
    for name, cam in cams.items():
        ps = [{"keypoints": keypoints(cam, p), "box": [0, 0, 10, 10]} for p in (people if name != "c1" else people[::-1])]  # another order in one camera
        stamp = f * 0.04 - (0.5 if (f == 0 and name == "c3") else 0) - (0.06 if (f == 2 and name == "c2") else 0)
        json.dump({"camera": name, "frame": f, "stamp": stamp, "people": ps}, open("%s/detections/%s_%d.json" % (out, name, f), "w"))
PY
check triangulate 0 "3 frame sets, 6 people triangulated; 1 views stale \(older than 0.1 s\), 1 going back in time" -- "$mcpl" hpe triangulate --calibration "$out/calibration.json" --detections "$d" --out "$out/people.jsonl"
if /usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
truth = json.load(open(out + "/truth.json"))
lines = [json.loads(l) for l in open(out + "/people.jsonl")]
assert len(lines) == 3, len(lines)
for l in lines:
    assert len(l["people"]) == 2, l
    for p in l["people"]:
        t = min(truth, key=lambda t: abs(t[0][0] - p["joints"][0][0]))
        err = max(sum((a - b) ** 2 for a, b in zip(j, tj)) ** 0.5 for j, tj in zip(p["joints"], t))
        assert err < 1.0, err
assert lines[0]["stale"] == ["c3"], lines[0]
assert lines[2]["backwards"] == ["c2"], lines[2]
assert sorted(p["id"] for p in lines[0]["people"]) == sorted(p["id"] for p in lines[2]["people"])
PY
then ok "two people per frame within 1 mm, the stale and the backward views named, the ids kept"; else bad "people.jsonl"; fi
check triangulate_bad_rotation 1 "bad_calibration.json: camera c2: an R that is not a rotation" -- "$mcpl" hpe triangulate --calibration "$out/bad_calibration.json" --detections "$d" --out "$out/x.jsonl"
mkdir -p "$out/unknown"
echo '{"camera": "c9", "frame": 0, "stamp": 0, "people": []}' > "$out/unknown/a.json"
check triangulate_unknown_camera 1 "a.json: camera 'c9' is not in the calibration" -- "$mcpl" hpe triangulate --calibration "$out/calibration.json" --detections "$out/unknown" --out "$out/x.jsonl"
echo '{"camera": "c0", "frame": 0, "stamp": "soon", "people": []}' > "$out/unknown/a.json"
check triangulate_bad_detection 1 "a.json: no 'stamp'" -- "$mcpl" hpe triangulate --calibration "$out/calibration.json" --detections "$out/unknown" --out "$out/x.jsonl"
check triangulate_no_folder 1 "not a folder of detection files" -- "$mcpl" hpe triangulate --calibration "$out/calibration.json" --detections "$out/none" --out "$out/x.jsonl"
check triangulate_no_calibration 1 "cannot be opened" -- "$mcpl" hpe triangulate --calibration "$out/none.json" --detections "$d" --out "$out/x.jsonl"
# hpe detect: a camera folder of one real photograph (opencv-doc's), its person and skeleton found.
mkdir -p "$out/images/c0" "$out/images/c7"
cp /usr/share/doc/opencv-doc/examples/data/messi5.jpg "$out/images/c0/c0_000012.jpg"
check detect_unknown_camera 1 "images/c7: camera 'c7' is not in" -- "$mcpl" hpe detect --calibration "$out/calibration.json" --images "$out/images" --out "$out/dets"
rmdir "$out/images/c7"
cp /usr/share/doc/opencv-doc/examples/data/messi5.jpg "$out/images/c0/c0-12.jpg"
check detect_same_frame_twice 1 "c0_000012.jpg: frame 12 again \(also .*c0-12.jpg\)" -- "$mcpl" hpe detect --calibration "$out/calibration.json" --images "$out/images" --out "$out/dets"
rm "$out/images/c0/c0-12.jpg"
check detect_wrong_size 1 "c0_000012.jpg: 548 x 342, but camera c0 is 1920 x 1080" -- "$mcpl" hpe detect --calibration "$out/calibration.json" --images "$out/images" --out "$out/dets"
# The photograph's own size for camera c0.
/usr/bin/python3 -c "
import json, sys
d = json.load(open(sys.argv[1])); d['c0']['resolution'] = [548, 342]; json.dump(d, open(sys.argv[2], 'w'))" "$out/calibration.json" "$out/photo_calibration.json"
echo "not an image" > "$out/images/c0/c0_000013.jpg"
check detect_not_an_image 1 "c0_000013.jpg: not a PNG, JPEG" -- "$mcpl" hpe detect --calibration "$out/photo_calibration.json" --images "$out/images" --out "$out/dets"
rm "$out/images/c0/c0_000013.jpg"
check detect 0 "1 images of 1 cameras, [1-9] people" -- "$mcpl" hpe detect --calibration "$out/photo_calibration.json" --images "$out/images" --out "$out/dets" --quiet
if /usr/bin/python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
assert d['camera'] == 'c0' and d['frame'] == 12, d
p = d['people'][0]
assert len(p['keypoints']) == 17 and sum(k[2] > 0.3 for k in p['keypoints']) >= 10, p
" "$out/dets/c0_12.json"; then ok "the detection file names the camera and frame, 17 keypoints, most confident"; else bad "dets/c0_12.json"; fi
# hpe show: the triangulated people over two cameras' frames (grey 1920 x 1080 images, the
# cameras' size): every joint of the two people lands inside both (3 frames x 2 people x 17
# joints x 2 cameras); an image of another size than its camera's is refused.
mkdir -p "$out/frames/c1" "$out/frames/c3"
/usr/bin/python3 - "$out/frames/c1/c1_0.png" <<'PY'
import struct, sys, zlib
w, h = 1920, 1080
raw = b"".join(b"\x00" + b"\x80" * w for _ in range(h))
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
PY
for f in 0 1 2; do for c in c1 c3; do [ -f "$out/frames/$c/${c}_$f.png" ] || cp "$out/frames/c1/c1_0.png" "$out/frames/$c/${c}_$f.png"; done; done
check show 0 "3 pictures in .*, 204 joints drawn inside the images" -- "$mcpl" hpe show --calibration "$out/calibration.json" --people "$out/people.jsonl" --images "$out/frames" --detections "$d" --out "$out/pictures"
exists "$out/pictures/frame_1.png"
cp /usr/share/doc/opencv-doc/examples/data/box_in_scene.png "$out/frames/c3/c3_2.png"
check show_wrong_size 1 "c3_2.png: 512 x 384, but camera c3 is 1920 x 1080" -- "$mcpl" hpe show --calibration "$out/calibration.json" --people "$out/people.jsonl" --images "$out/frames" --out "$out/pictures2"
echo '{"frame": 1, "people": [{"id": 0}]}' > "$out/bad_people.jsonl"
check show_bad_line 1 "bad_people.jsonl:1: not a frame set" -- "$mcpl" hpe show --calibration "$out/calibration.json" --people "$out/bad_people.jsonl" --images "$out/frames" --out "$out/pictures2"
# A frame or an id that no int holds (nlohmann's get<> of 1e300 is undefined behaviour).
echo '{"frame": 1e300, "people": []}' > "$out/big_frame.jsonl"
check show_frame_not_whole 1 "big_frame.jsonl:1: frame 1e\+300 is not a whole number >= 0" -- "$mcpl" hpe show --calibration "$out/calibration.json" --people "$out/big_frame.jsonl" --images "$out/frames" --out "$out/pictures2"
echo '{"frame": 1, "people": [{"id": 2.5, "joints": []}]}' > "$out/half_id.jsonl"
check show_id_not_whole 1 "half_id.jsonl:1: person id 2.5 is not a whole number" -- "$mcpl" hpe show --calibration "$out/calibration.json" --people "$out/half_id.jsonl" --images "$out/frames" --out "$out/pictures2"
check show_no_camera_folder 1 "no folder named after a camera" -- "$mcpl" hpe show --calibration "$out/calibration.json" --people "$out/people.jsonl" --images "$out/images/c0" --out "$out/pictures2"
finish
