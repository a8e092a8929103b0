#!/usr/bin/env bash
# End-to-end checks of mcpl dse: a small sweep of the clamp, the files it writes, the front it
# prints, --pick writing a design that mcpl lower takes, and the errors for bad sweeps.
# Usage: cli_dse_test.sh path/to/mcpl source_dir outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
urdf="$src/data/objects/clamp/clamp.urdf"
scene="$src/data/scenes/annotations/clamp_0000000000_poses.yaml"
small=(--algorithms nbp,pf --raster-cores 1,4 --pairwise-cores 1,2 --raster-mem 80 --particles 16 --iterations 2 --threads 2)

check dse 0 "Pareto front \(time, energy, error\): [1-9]" -- "$mcpl" dse --urdf "$urdf" --scene "$scene" "${small[@]}" --out "$out/d" \
  --pick energy=min
if grep -Eq "dse [0-9]+/6 configurations .* left" "$out/dse.log"; then ok "dse shows progress with the time left"; else bad "no progress with time left"; fi
for f in dse.csv dse.json dse.svg dse.png synth.yaml runtime.yaml; do exists "$out/d/$f"; done
if [ "$(wc -l < "$out/d/dse.csv")" = 7 ]; then ok "dse.csv has a row per configuration"; else bad "dse.csv rows: $(wc -l < "$out/d/dse.csv")"; fi
if grep -q "^picked (energy=min): " "$out/dse.log"; then ok "dse says what it picked"; else bad "dse picked nothing"; fi
if command -v python3 >/dev/null; then
  if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert len(d['points'])==6 and d['cpu_runs']==4" "$out/d/dse.json" 2>/dev/null; then
    ok "dse.json parses, 6 points from 4 CPU runs"; else bad "dse.json"; fi
  if python3 -c "import sys, xml.dom.minidom as m; m.parse(sys.argv[1])" "$out/d/dse.svg" 2>/dev/null; then ok "dse.svg is XML"; else bad "dse.svg is not XML"; fi
fi
# The picked design is a design: mcpl lower takes it.
check dse_pick_lowers 0 "" -- "$mcpl" lower --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" --out "$out/l"
check dse_pick_time 0 "picked \(time=min\)" -- "$mcpl" dse --urdf "$urdf" --scene "$scene" "${small[@]}" --out "$out/t" --pick time=min --quiet

# Bad input: one clear message, before anything runs.
check dse_unknown_algorithm 1 "unknown algorithm 'gpu-pf'" -- "$mcpl" dse --urdf "$urdf" --scene "$scene" --algorithms nbp,gpu-pf --out "$out/x"
check dse_zero_cores 1 "--raster-cores: 0 is not allowed" -- "$mcpl" dse --urdf "$urdf" --scene "$scene" --raster-cores 0,4 --out "$out/x"
check dse_negative_cores 1 "--pairwise-cores: -1 is not allowed" -- "$mcpl" dse --urdf "$urdf" --scene "$scene" --pairwise-cores=-1 --out "$out/x"
check dse_memory_too_big 1 "--raster-mem: 700 x 700 is larger than the image" -- "$mcpl" dse --urdf "$urdf" --scene "$scene" --raster-mem 80,700 --out "$out/x"
check dse_bad_pick 1 "unknown quantity 'speed'" -- "$mcpl" dse --urdf "$urdf" --scene "$scene" --pick speed=1ms --out "$out/x"
check dse_unmeetable_pick 1 "no configuration meets time <= 1e-06 ms" -- "$mcpl" dse --urdf "$urdf" --scene "$scene" "${small[@]}" --pick time=1ns --out "$out/u" --quiet
exists "$out/u/dse.csv"
if [ ! -e "$out/u/synth.yaml" ]; then ok "an unmet --pick writes no synth.yaml"; else bad "an unmet --pick wrote synth.yaml"; fi
check dse_missing_scene 1 "no such|cannot|not found|missing" -- "$mcpl" dse --urdf "$urdf" --scene "$out/nope/clamp_0000000000_poses.yaml" --out "$out/x"
if [ ! -e "$out/x" ]; then ok "a refused sweep makes no --out folder"; else bad "a refused sweep made --out"; fi

finish
