#!/usr/bin/env bash
# End-to-end checks of mcpl gaze: a generated sequence, the pipeline run on it (as a folder of
# images), its JSON lines, and the bad inputs of the gaze file and the video.
# Usage: cli_gaze_test.sh path/to/mcpl source_dir outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
s="$out/seq"
check gaze_sequence 0 "wrote 30 frames of 1280 x 720" -- "$mcpl" gaze sequence --out "$s" --seed 4 --frames 30 --quiet
for f in gaze.csv truth.csv classes.txt sequence.json frames/000000.jpg frames/000029.jpg; do exists "$s/$f"; done
check gaze_run 0 "30 frames of 1280 x 720, an estimate in [1-9]" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/run.jsonl"
if grep -Eq "mcpl: gaze run: 25 frames \([0-9.]+ fps\)" "$out/gaze_run.log"; then ok "gaze run shows progress"; else bad "gaze run shows no progress"; fi
if [ "$(wc -l < "$out/run.jsonl")" = 30 ]; then ok "a JSON line per frame"; else bad "run.jsonl lines: $(wc -l < "$out/run.jsonl")"; fi
if command -v python3 >/dev/null; then
  if python3 -c "
import json, sys
for l in open(sys.argv[1]):
    d = json.loads(l)
    assert set(['frame', 'gaze', 'points_used', 'points_rejected', 'ms']) <= set(d), d
    assert d['gaze'] is None or len(d.get('proposals', [])) == 9
" "$out/run.jsonl"; then ok "every line has frame, gaze, points, ms and 9 proposals"; else bad "run.jsonl fields"; fi
fi
check gaze_eval 0 "KDE after outlier rejection \(ours\) +median" -- "$mcpl" gaze eval --video "$s/frames" --gaze "$s/gaze.csv" --truth "$s/truth.csv" --skip 12
check gaze_eval_json 0 "\"kde_with_rejection\"" -- "$mcpl" gaze eval --video "$s/frames" --gaze "$s/gaze.csv" --truth "$s/truth.csv" --json
check gaze_eval_bad_truth 1 "gaze.csv:1: the header must be 'frame,x,y,class,x0,y0,x1,y1'" -- "$mcpl" gaze eval --video "$s/frames" --gaze "$s/gaze.csv" --truth "$s/gaze.csv"
# A real video file (opencv-doc's), not a folder of images.
check gaze_run_video 0 "5 frames of 768 x 576" -- "$mcpl" gaze run --video /usr/share/doc/opencv-doc/examples/data/vtest.avi --gaze "$s/gaze.csv" --out "$out/v.jsonl" --frames 5
check gaze_run_paper 0 "an estimate in" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/paper.jsonl" --no-rejection --frames 10

# Bad input: one clear message naming the file (and the line), exit 1, no output file.
printf 'time,x,y\n0,1,2\n' > "$out/header.csv"
printf 'frame,x,y\n0,1,2\n1,nan,3\n' > "$out/nan.csv"
printf 'frame,x,y\n0,1,2\nabc,1,2\n' > "$out/frame.csv"
check gaze_bad_header 1 "header.csv:1: the header must be 'frame,x,y'" -- "$mcpl" gaze run --video "$s/frames" --gaze "$out/header.csv" --out "$out/x.jsonl"
check gaze_nan 1 "nan.csv:3: x 'nan' is not a finite number" -- "$mcpl" gaze run --video "$s/frames" --gaze "$out/nan.csv" --out "$out/x.jsonl"
check gaze_bad_frame 1 "frame.csv:3: frame 'abc' is not a whole number" -- "$mcpl" gaze run --video "$s/frames" --gaze "$out/frame.csv" --out "$out/x.jsonl"
check gaze_no_video 1 "nope.avi: no such video file or image folder" -- "$mcpl" gaze run --video "$out/nope.avi" --gaze "$s/gaze.csv" --out "$out/x.jsonl"
printf 'not a video' > "$out/fake.avi"
check gaze_not_a_video 1 "fake.avi: cannot be opened as a video|fake.avi: no frame could be read" -- "$mcpl" gaze run --video "$out/fake.avi" --gaze "$s/gaze.csv" --out "$out/x.jsonl"
mkdir -p "$out/empty"
check gaze_empty_folder 1 "a folder with no images" -- "$mcpl" gaze run --video "$out/empty" --gaze "$s/gaze.csv" --out "$out/x.jsonl"
if [ ! -e "$out/x.jsonl" ]; then ok "a refused run writes no output"; else bad "a refused run wrote x.jsonl"; fi
check gaze_bad_window 2 "" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/x.jsonl" --window 0
check gaze_bad_media 1 "nomedia: no such folder .*opencv-doc" -- "$mcpl" gaze sequence --out "$out/m" --media "$out/nomedia" --frames 2 --quiet
if [ ! -e "$out/m" ]; then ok "a refused sequence makes no --out folder"; else bad "a refused sequence made --out"; fi
finish
