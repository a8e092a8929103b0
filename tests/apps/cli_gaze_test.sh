#!/usr/bin/env bash
# End-to-end checks of mcpl gaze: a generated sequence, the pipeline run on it (as a folder of
# images) with the recognition (the converted backbone, the committed weights), its JSON lines,
# a small training run, and the bad inputs of the gaze file, the video, the backbone and the
# weights.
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
    assert set(['frame', 'gaze', 'points_used', 'points_rejected', 'box', 'class', 'probabilities', 'ms']) <= set(d), d
    assert d['gaze'] is None or len(d.get('proposals', [])) == 9
    if d['gaze'] is not None:
        assert abs(sum(d['probabilities'].values()) - 1) < 1e-4, d
        assert d['class'] in d['probabilities'], d
        assert (d['box'] is None) == (d['class'] == 'none'), d
        assert d['box'] is None or d['box'] in d['proposals'], d
        assert set(['backbone', 'reduction', 'roi_heads', 'mil', 'latency']) <= set(d['ms']), d
" "$out/run.jsonl"; then ok "every line has frame, gaze, points, box, class, probabilities, ms and 9 proposals"; else bad "run.jsonl fields"; fi
fi
check gaze_run_no_recognition 0 "an estimate in" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/norec.jsonl" --no-recognition --frames 5
if ! grep -q '"class"' "$out/norec.jsonl"; then ok "--no-recognition leaves the class out"; else bad "--no-recognition wrote a class"; fi
check gaze_eval 0 "KDE after outlier rejection \(ours\) +median" -- "$mcpl" gaze eval --video "$s/frames" --gaze "$s/gaze.csv" --truth "$s/truth.csv" --skip 12
if grep -Eq "recognition over [0-9]+ frames: accuracy [01][.][0-9]+" "$out/gaze_eval.log"; then ok "gaze eval scores the recognition"; else bad "gaze eval: no recognition line"; fi
check gaze_eval_json 0 "\"mean_iou\"" -- "$mcpl" gaze eval --video "$s/frames" --gaze "$s/gaze.csv" --truth "$s/truth.csv" --json
check gaze_eval_bad_truth 1 "gaze.csv:1: the header must be 'frame,x,y,class,x0,y0,x1,y1'" -- "$mcpl" gaze eval --video "$s/frames" --gaze "$s/gaze.csv" --truth "$s/gaze.csv"
# A real video file (opencv-doc's), not a folder of images.
# The PS/PL partition: every module measured, the paper's assignment beside, JSON and picture.
check gaze_partition 0 "paper's Tables 1-2 \(SIFT \+ Backbone on the PL\)" -- "$mcpl" gaze partition --video "$s/frames" --gaze "$s/gaze.csv" \
  --json "$out/partition.json" --picture "$out/partition.png" --quiet
exists "$out/partition.json"
exists "$out/partition.png"
check gaze_partition_json 0 "\"schema\": \"mcpl.gaze.partition/1\"" -- grep -m1 schema "$out/partition.json"
check gaze_partition_a53 0 "no assignment meets both targets" -- "$mcpl" gaze partition --video "$s/frames" --gaze "$s/gaze.csv" --ps a53 --ps-cores 4 --quiet
check gaze_partition_loose 0 "chosen: all on the PS" -- "$mcpl" gaze partition --video "$s/frames" --gaze "$s/gaze.csv" --frame-ms 1000 --latency-ms 1000 --quiet
check gaze_partition_no_cnn 1 "drop --no-recognition" -- "$mcpl" gaze partition --video "$s/frames" --gaze "$s/gaze.csv" --no-recognition
check gaze_partition_bad_ps 2 "ps" -- "$mcpl" gaze partition --video "$s/frames" --gaze "$s/gaze.csv" --ps gpu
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
check gaze_no_camera 1 "/dev/video97: no such camera" -- "$mcpl" gaze run --video /dev/video97 --gaze "$s/gaze.csv" --out "$out/x.jsonl"
printf 'not a video' > "$out/fake.avi"
check gaze_not_a_video 1 "fake.avi: cannot be opened as a video|fake.avi: no frame could be read" -- "$mcpl" gaze run --video "$out/fake.avi" --gaze "$s/gaze.csv" --out "$out/x.jsonl"
mkdir -p "$out/empty"
check gaze_empty_folder 1 "a folder with no images" -- "$mcpl" gaze run --video "$out/empty" --gaze "$s/gaze.csv" --out "$out/x.jsonl"
check gaze_backbone_vector 1 "vector.onnx: its output has shape \[1, 3\]; the recognition needs a feature map" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/x.jsonl" --backbone "$src/tests/data/dnn/vector.onnx"
printf 'not a network' > "$out/fake.onnx"
check gaze_backbone_junk 1 "fake.onnx: does not load as an ONNX network" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/x.jsonl" --backbone "$out/fake.onnx"
check gaze_backbone_channels 1 "map.onnx: gives 4 channels; the weights .* were trained on [0-9]+" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/x.jsonl" --backbone "$src/tests/data/dnn/map.onnx"
check gaze_no_weights 1 "no committed weights for --channels 77 \(train them" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/x.jsonl" --channels 77
check gaze_bad_weights 1 "fake.onnx: not a recognition weights file" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/x.jsonl" --weights "$out/fake.onnx"
if [ ! -e "$out/x.jsonl" ]; then ok "a refused run writes no output"; else bad "a refused run wrote x.jsonl"; fi

# Training: a small run, its files, and the weights in the pipeline.
check gaze_train 0 "wrote 1 weight files" -- "$mcpl" gaze train --out "$out/train" --channels 8 --sequences 1 --test-seed 50 --test-sequences 1 --frames 6 --epochs 2 --quiet
for f in head-ch8.bin training.json training.svg training.png; do exists "$out/train/$f"; done
check gaze_run_trained 0 "an object recognised in" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/t.jsonl" --weights "$out/train/head-ch8.bin" --frames 20
# The picture, the profile and the balancing of this graph.
check gaze_picture 0 "and $out/pic.png" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/p.jsonl" --frames 20 --picture "$out/pic.png" --quiet
exists "$out/pic.png"
check gaze_profile 0 "BOTTLENECK: process '[a-z_]+'" -- "$mcpl" gaze profile --video "$s/frames" --gaze "$s/gaze.csv" --frames 15 --out "$out/prof" --quiet
for f in report.txt report.json profile.json trace.json graph.dot; do exists "$out/prof/$f"; done
check gaze_balance 0 "^balanced: " -- "$mcpl" gaze balance --video "$s/frames" --gaze "$s/gaze.csv" --frames 15 --model dataflow --max-copies 2 --out "$out/bal" --quiet
exists "$out/bal/balance.json"
check gaze_replicas_bad 1 "'gaze_alignment' cannot be replicated" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/x.jsonl" --replicas gaze_alignment=2
check gaze_replicas_syntax 1 "--replicas: 'backbone' is not stage=copies" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/x.jsonl" --replicas backbone
check gaze_run_replicated 0 "an object recognised in" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/rep.jsonl" --frames 20 --replicas backbone=2,roi_heads=2 --quiet
if cmp -s <(sed 's/"ms":{[^}]*}//' "$out/p.jsonl") <(sed 's/"ms":{[^}]*}//' "$out/rep.jsonl"); then ok "replicated stages give the same lines"; else bad "replicated run differs"; fi
check gaze_train_overlap 1 "the test seeds overlap the training seeds" -- "$mcpl" gaze train --out "$out/t2" --sequences 5 --test-seed 3
check gaze_train_bad_channels 1 "--channels: 0 is not a channel count" -- "$mcpl" gaze train --out "$out/t3" --channels 32,0
check gaze_bad_window 2 "" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/x.jsonl" --window 0
check gaze_bad_media 1 "nomedia: no such folder .*opencv-doc" -- "$mcpl" gaze sequence --out "$out/m" --media "$out/nomedia" --frames 2 --quiet
if [ ! -e "$out/m" ]; then ok "a refused sequence makes no --out folder"; else bad "a refused sequence made --out"; fi
finish
