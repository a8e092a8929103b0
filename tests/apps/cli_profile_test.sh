#!/usr/bin/env bash
# End-to-end checks of mcpl profile (and mcpl example --report): the files it writes, the
# bottleneck its report names, the errors for bad input.
# Usage: cli_profile_test.sh path/to/mcpl source_dir outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
scene="$src/data/scenes/annotations/clamp_0000000000_poses.yaml"

check configure 0 "synth.yaml" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --particles 16 --iterations 2 \
  --raster-cores 2 --out "$out/d"
check profile 0 "BOTTLENECK: (stage|process) '" -- "$mcpl" profile --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/p" --threads 2
if grep -q "iteration 2/2" "$out/profile.log"; then ok "profile prints progress per iteration"; else bad "no progress lines"; fi
for f in report.txt report.json profile.json trace.json graph.dot graph.svg occupancy.svg; do exists "$out/p/$f"; done
if grep -Eq "^BOTTLENECK: (stage|process) '[^']+' \(" "$out/p/report.txt"; then ok "report.txt names a bottleneck"; else bad "report.txt names no bottleneck"; fi
if grep -q "claim (the first paper, Section 5.2" "$out/p/report.txt"; then ok "report.txt judges the paper's claim"; else bad "no paper claim"; fi
if grep -q '"schema": "mcpl.profile_report/2"' "$out/p/report.json"; then ok "report.json schema"; else bad "report.json schema"; fi
if grep -q '"schema": "mcpl.profile/1"' "$out/p/profile.json"; then ok "profile.json schema"; else bad "profile.json schema"; fi
if grep -q '"traceEvents"' "$out/p/trace.json"; then ok "trace.json is a Chrome trace"; else bad "trace.json"; fi
if head -2 "$out/p/occupancy.svg" | grep -q "<svg" && tail -1 "$out/p/occupancy.svg" | grep -q "</svg>"; then ok "occupancy.svg"; else bad "occupancy.svg"; fi
if command -v python3 >/dev/null; then
  if python3 -c "import json,sys; json.load(open(sys.argv[1])); json.load(open(sys.argv[2])); json.load(open(sys.argv[3]))" \
      "$out/p/report.json" "$out/p/profile.json" "$out/p/trace.json" 2>/dev/null; then ok "the JSON files parse"; else bad "a JSON file does not parse"; fi
  if python3 -c "import sys, xml.dom.minidom as m; m.parse(sys.argv[1])" "$out/p/occupancy.svg" 2>/dev/null; then ok "occupancy.svg is XML"; else bad "occupancy.svg is not XML"; fi
fi
check profile_sequential 0 "BOTTLENECK" -- "$mcpl" profile --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" \
  --out "$out/ps" --executor sequential --quiet
# The FPGA's prediction beside the CPU's profile: a time per iteration, the bottleneck, in the report too.
check profile_fpga 0 "predicted on the FPGA \(per-stream datapath\) at 200.* ms per iteration" -- "$mcpl" profile --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/pf" --model fpga --quiet
check profile_fpga_bottleneck 0 "bottleneck on the FPGA \(per-stream\): .*_unary" -- cat "$out/pf/report.txt"
check profile_fpga_shared 0 "predicted on the FPGA \(shared datapath\)" -- cat "$out/pf/report.txt"
check profile_fpga_power 0 "power: [0-9.]+ W \(static .*energy per iteration: [0-9.]+ mJ" -- cat "$out/pf/report.txt"
check profile_bad_model 2 "model" -- "$mcpl" profile --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" \
  --out "$out/pf2" --model gpu

# Bad input: one clear message, exit 1 (2 for a command line not understood).
check profile_missing_scene 1 "no such|cannot|not found|missing" -- "$mcpl" profile --synth "$out/d/synth.yaml" \
  --runtime "$out/d/runtime.yaml" --scene "$out/nope/clamp_0000000000_poses.yaml" --out "$out/x"
check profile_other_object 1 "shows 'screwdriver'" -- "$mcpl" profile --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$src/data/scenes/annotations/screwdriver_0000000000_poses.yaml" --out "$out/x"
touch "$out/a_file"
check profile_out_is_a_file 1 "not a folder" -- "$mcpl" profile --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/a_file"
check profile_no_out 2 "out" -- "$mcpl" profile --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene"
check profile_bad_executor 2 "executor" -- "$mcpl" profile --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" \
  --out "$out/x" --executor gpu

# The same analysis on the example graph.
check example_report 0 "bottleneck: likelihood" -- "$mcpl" example --threads 2 --frames 20 --report "$out/example_report.txt"
if grep -q "^BOTTLENECK: stage 'likelihood'" "$out/example_report.txt"; then ok "example report names the likelihood stage"; else bad "example report"; fi
check example_report_json 0 "" -- "$mcpl" example --threads 2 --frames 20 --report "$out/example_report.json"
if grep -q '"mcpl.profile_report/2"' "$out/example_report.json"; then ok "example report as JSON"; else bad "example report JSON"; fi

finish
