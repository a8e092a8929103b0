#!/usr/bin/env bash
# End-to-end checks of `mcpl lower --graph gaze` and scripts/csim.sh on the gaze pipeline's noise
# reduction and proposals: lowered in the region's fixed point on a generated sequence and on a
# recording given with --video/--gaze (with and without the outlier rejection), in double and
# float too; both simulations of each must give the CPU graph's run bit for bit; then a flipped
# byte in the recording, and the bad inputs.
# Usage: cli_lower_gaze_test.sh MCPL SOURCE_DIR OUTDIR
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
csim="$src/scripts/csim.sh"

# A recording of our generator's, given as a user's video and gaze file would be.
s="$out/seq"
check sequence 0 "wrote 60 frames" -- "$mcpl" gaze sequence --out "$s" --seed 9 --frames 60 --quiet

# simulate NAME FRAMES: both simulations of the project pass on every frame.
simulate() {
  check "$1.csim" 0 "tb: PASS: $2 frames" -- "$csim" "$out/$1.prj"
  check "$1.concurrent" 0 "tb: PASS: $2 frames" -- "$csim" "$out/$1.prj" --concurrent
}

check generated.lower 0 "recorded: 40 frames of the CPU graph in fixed \(ap_fixed<32,13>\)" -- \
  "$mcpl" lower --graph gaze --frames 40 --out "$out/generated.prj"
simulate generated 40
check generated.no_sequence_left 1 "" -- test -e "$out/generated.prj.sequence"
check recording.lower 0 "recorded: 60 frames" -- "$mcpl" lower --graph gaze --video "$s/frames" --gaze "$s/gaze.csv" --out "$out/recording.prj"
simulate recording 60
check paper.lower 0 "recorded: 60 frames" -- "$mcpl" lower --graph gaze --video "$s/frames" --gaze "$s/gaze.csv" --no-rejection --bandwidth 2 \
  --out "$out/paper.prj"
simulate paper 60
check double.lower 0 "in double" -- "$mcpl" lower --graph gaze --video "$s/frames" --gaze "$s/gaze.csv" --numeric double --frames 30 --out "$out/double.prj"
simulate double 30
check float.lower 0 "in float" -- "$mcpl" lower --graph gaze --video "$s/frames" --gaze "$s/gaze.csv" --numeric float --frames 30 --out "$out/float.prj"
simulate float 30

# The project: the formats, the dataflow region, the streams at the CPU graph's depth.
check sizes 0 "typedef ap_fixed<32, 13> number_t" -- grep -m1 "ap_fixed<32, 13>" "$out/recording.prj/src/sizes.h"
check pragma 0 "#pragma HLS DATAFLOW" -- grep -m1 "#pragma HLS DATAFLOW" "$out/recording.prj/src/region.cpp"
check calls 0 "MCPL_DATAFLOW_CALL\(noise_reduction<number_t>" -- grep -m1 "noise_reduction<number_t>" "$out/recording.prj/src/region.cpp"
check depth 0 "recorded: 10 frames" -- "$mcpl" lower --graph gaze --frames 10 --depth 3 --out "$out/depth3.prj"
check depth.pragma 0 "STREAM variable=estimate depth=3" -- grep -m1 "variable=estimate " "$out/depth3.prj/src/region.cpp"
check region_json 0 "\"write_result\"" -- grep -m1 "\"write_result\"" "$out/recording.prj/region.json"
check manifest 0 "\"graph\": \"gaze\"" -- grep -m1 "\"graph\"" "$out/recording.prj/tb/record.bin.json"
check double_tcl 0 "MCPL_NUMERIC_DOUBLE" -- grep -m1 "set cflags" "$out/double.prj/run_hls.tcl"

# The fixed-point run of the whole graph: the same numbers the recording holds.
check run_fixed 0 "" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --no-recognition --numeric fixed --out "$out/fixed.jsonl" --quiet
check run_fixed.lines 0 "^60$" -- bash -c "wc -l < '$out/fixed.jsonl'"

# A flipped byte of a recorded output: the testbench names the call, the frame and the field.
python3 - "$out/recording.prj/tb/record.bin" "$out/flipped.bin" <<'PY'
import struct, sys
d = bytearray(open(sys.argv[1], 'rb').read())
i = 8
while i < len(d):
    (n,) = struct.unpack_from('<I', d, i); i += 4
    name = d[i:i + n].decode(); i += n
    (b,) = struct.unpack_from('<Q', d, i); i += 8
    if name == 'result/5': d[i + 8] ^= 1  # estimate.x's low byte
    i += b
open(sys.argv[2], 'wb').write(d)
PY
check flipped 1 "first difference: call 5 \(frame 4\), estimate.x" -- "$csim" "$out/recording.prj" --record "$out/flipped.bin"

# Bad inputs: each named, nothing written.
check too_wide 1 "bandwidth of 30 px is too wide" -- "$mcpl" lower --graph gaze --frames 5 --bandwidth 30 --out "$out/wide.prj"
check too_wide.nothing 1 "" -- test -e "$out/wide.prj"
check fixed_narrow 1 "bandwidth of 0.1 px is too narrow for the region" -- "$mcpl" lower --graph gaze --video "$s/frames" --gaze "$s/gaze.csv" \
  --bandwidth 0.1 --out "$out/narrow.prj"
check run_fixed_narrow 1 "numeric fixed: a bandwidth of 0.1 px is too small for ap_fixed<32,13>" -- "$mcpl" gaze run --video "$s/frames" --gaze "$s/gaze.csv" --no-recognition \
  --numeric fixed --bandwidth 0.1 --out "$out/n.jsonl"
check video_alone 1 "--video and --gaze go together" -- "$mcpl" lower --graph gaze --video "$s/frames" --out "$out/x.prj"
check pose_options 1 "--synth, --runtime and --scene are a pose design's" -- "$mcpl" lower --graph gaze --synth "$s/gaze.csv" --out "$out/x.prj"
check no_video 1 "nothing.mp4" -- "$mcpl" lower --graph gaze --video "$out/nothing.mp4" --gaze "$s/gaze.csv" --out "$out/x.prj"
check pose_needs_design 1 "--synth and --runtime are required \(or --graph gaze\)" -- "$mcpl" lower --out "$out/x.prj"
check graph_unknown 2 "graph" -- "$mcpl" lower --graph hpe --out "$out/x.prj"
check not_a_project 1 "not a lowered project" -- "$mcpl" lower --graph gaze --frames 5 --out "$s"
check nothing_x 1 "" -- test -e "$out/x.prj"

finish
