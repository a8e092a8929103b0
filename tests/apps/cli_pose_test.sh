#!/usr/bin/env bash
# End-to-end checks of the pose commands: mcpl configure, run and eval as a user types them, on
# the committed scenes with small designs; their outputs, files and errors.
# Usage: cli_pose_test.sh path/to/mcpl source_dir outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
scene="$src/data/scenes/annotations/clamp_0000000000_poses.yaml"

check configure 0 "synth.yaml" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --algorithm nbp \
  --particles 24 --iterations 3 --raster-cores 2 --out "$out/nbp"
check configure_pf 0 "runtime.yaml" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --algorithm parts-pf \
  --particles 24 --iterations 3 --out "$out/ppf"
check configure_bad_algorithm 2 "algorithm" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --algorithm icp --out "$out/x"
check configure_zero_particles 2 "particles" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --particles 0 --out "$out/x"
check configure_bad_pixel_step 2 "pixel-step" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --pixel-step 0 --out "$out/x"
if grep -q '^pixel_step: 3' "$out/nbp/synth.yaml"; then ok "configure's default pixel step is 3"; else bad "synth.yaml lacks pixel_step: 3"; fi

check run 0 "ADD-S" -- "$mcpl" run --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene" --threads 2 \
  --overlay "$out/overlay.png" --profile "$out/profile.json" --trace "$out/trace.json" --svg "$out/graph.svg"
check run_progress 0 "iteration 3/3" -- "$mcpl" run --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene"
for f in overlay.png profile.json trace.json graph.svg; do exists "$out/$f"; done
# The overlay is drawn at the camera's resolution, whatever the design's pixel step.
png_size=$(od -An -tu1 -j16 -N8 "$out/overlay.png" | awk '{print $1*16777216+$2*65536+$3*256+$4 "x" $5*16777216+$6*65536+$7*256+$8}')
if [ "$png_size" = "640x480" ]; then ok "overlay at 640x480"; else bad "overlay is $png_size, not 640x480"; fi
check run_json 0 '"output_hash"' -- "$mcpl" run --json --quiet --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene"
for key in algorithm iterations particles per_iteration_ms parts trans_err_cm rot_err_deg add_s_cm peak_rss_mb; do
  if grep -q "\"$key\"" "$out/run_json.log"; then ok "run --json has $key"; else bad "run --json lacks $key"; fi
done
# The same hash from both executors, any thread count and the fused loop.
hash() { grep '"output_hash"' | head -1; }
h1=$("$mcpl" run --json --quiet --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene" --executor sequential | hash)
h2=$("$mcpl" run --json --quiet --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene" --threads 2 | hash)
h3=$("$mcpl" run --json --quiet --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene" --fused | hash)
if [ -n "$h1" ] && [ "$h1" = "$h2" ] && [ "$h1" = "$h3" ]; then ok "same output_hash: sequential, tbb x2, fused"; else bad "hashes differ: '$h1' '$h2' '$h3'"; fi
# Particles a token: the default burst (the largest dividing the 24 particles: 8), the FPGA's
# stream (1) and 3 give the same beliefs; the progress line names the burst; a bad one refused.
h4=$("$mcpl" run --json --quiet --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene" --threads 2 --burst 1 | hash)
h5=$("$mcpl" run --json --quiet --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene" --burst 3 | hash)
if [ -n "$h4" ] && [ "$h1" = "$h4" ] && [ "$h1" = "$h5" ]; then ok "same output_hash: burst 1, 3 and the default"; else bad "hashes differ across bursts: '$h1' '$h4' '$h5'"; fi
check run_burst_line 0 "8 particles a token" -- "$mcpl" run --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene"
check run_bad_burst 1 "burst of 5 particles: it must be 1 to 8 and divide the 24" -- "$mcpl" run --synth "$out/nbp/synth.yaml" \
  --runtime "$out/nbp/runtime.yaml" --scene "$scene" --burst 5
check run_burst_range 2 "burst" -- "$mcpl" run --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene" --burst 9
check run_parts_pf 0 "parts-pf on clamp_0000000000" -- "$mcpl" run --synth "$out/ppf/synth.yaml" --runtime "$out/ppf/runtime.yaml" --scene "$scene"

# Bad input: one clear message, a non-zero exit.
check run_missing_scene 1 "no such|cannot|not found|missing" -- "$mcpl" run --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" \
  --scene "$out/nope/clamp_0000000000_poses.yaml"
check run_other_object 1 "shows 'screwdriver'" -- "$mcpl" run --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" \
  --scene "$src/data/scenes/annotations/screwdriver_0000000000_poses.yaml"
sed 's/^particles: .*/particles: 0/' "$out/nbp/runtime.yaml" > "$out/zero.yaml"
check run_zero_particles 1 "zero.yaml.*particles|particles.*zero.yaml" -- "$mcpl" run --synth "$out/nbp/synth.yaml" --runtime "$out/zero.yaml" --scene "$scene"
sed 's/^  depth_lambda: .*/  depth_lambda: .nan/' "$out/nbp/runtime.yaml" > "$out/nan.yaml"
check run_nan 1 "depth_lambda" -- "$mcpl" run --synth "$out/nbp/synth.yaml" --runtime "$out/nan.yaml" --scene "$scene"
sed 's/^algorithm: .*/algorithm: icp/' "$out/nbp/synth.yaml" > "$out/icp.yaml"
check run_unknown_algorithm 1 "icp" -- "$mcpl" run --synth "$out/icp.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene"

# eval over a small set: two clamp frames, tiny designs.
mkdir -p "$out/set/annotations" "$out/set/images/test" "$out/set/objects"
cp -r "$src/data/scenes/objects/." "$out/set/objects/"
cp "$src/data/scenes/labels.txt" "$out/set/"
mkdir -p "$out/objects" && cp -r "$src/data/objects/clamp" "$out/objects/"  # the target's URDF, as the frames name it
for i in 0 1; do
  id=clamp_000000000$i
  cp "$src/data/scenes/annotations/${id}_"* "$out/set/annotations/"
  cp "$src/data/scenes/images/test/${id}_"* "$out/set/images/test/"
done
check eval 0 "clamp \| 2 \|" -- "$mcpl" eval --scenes "$out/set" --particles 16 --iterations 2 --table "$out/eval.md"
exists "$out/eval.md"
check eval_json 0 '"success_rate"' -- "$mcpl" eval --scenes "$out/set" --particles 16 --iterations 2 --algorithm pf --json --quiet --table "$out/eval_pf.md"
check eval_empty 1 "no images/ folder|no frames" -- "$mcpl" eval --scenes "$out/nbp"

# mcpl graph: the design's graph as data and as a picture, without running it.
check graph 0 "replicated stages" -- "$mcpl" graph --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene"
check graph_stage 0 "belief_unary x 2" -- "$mcpl" graph --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene"
check graph_json 0 '"schema": "mcpl.graph/1"' -- "$mcpl" graph --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene" \
  --json --dot "$out/graph_structure.dot"
check graph_json_valid 0 "" -- python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['groups'] and d['channels'][0]['depth'] > 0" \
  "$out/graph_json.log"
# Rates: consistent, every channel's tokens per iteration known, one firing of each resampler.
check graph_json_rates 0 "" -- python3 -c "
import json,sys
d=json.load(open(sys.argv[1]))
assert d['rates']['consistent'], d['rates']
assert all(c['tokens_per_iteration'] for c in d['channels']), [c['name'] for c in d['channels'] if not c['tokens_per_iteration']]
assert all(p['firings_per_iteration'] == '1' for p in d['processes'] if p['kind'] == 'resampler')
" "$out/graph_json.log"
check graph_clusters 0 "subgraph \"cluster_" -- cat "$out/graph_structure.dot"
check graph_full 0 "" -- "$mcpl" graph --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$scene" --full --dot "$out/graph_full.dot"
if grep -q "cluster_" "$out/graph_full.dot"; then bad "graph --full is clustered"; else ok "graph --full is flat"; fi
check graph_bad_scene 1 "no such file" -- "$mcpl" graph --synth "$out/nbp/synth.yaml" --runtime "$out/nbp/runtime.yaml" --scene "$out/nothing"

finish
