#!/usr/bin/env bash
# End-to-end checks of mcpl fifo-size: the table, the check run, synth.yaml with fifo_depths
# that a second run (mcpl run) accepts, the errors for bad input.
# Usage: cli_fifo_size_test.sh path/to/mcpl source_dir outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
scene="$src/data/scenes/annotations/clamp_0000000000_poses.yaml"

check configure 0 "synth.yaml" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --particles 16 --iterations 2 \
  --raster-cores 2 --out "$out/d"
check fifo_size 0 "check: a real run at the sized depths completed" -- "$mcpl" fifo-size --synth "$out/d/synth.yaml" \
  --runtime "$out/d/runtime.yaml" --scene "$scene" --out "$out/f" --threads 2
if grep -Eq "^channel +given +needed +max-seen" "$out/f/fifo_sizing.txt"; then ok "the table's header"; else bad "no table"; fi
if grep -q "replayed makespan: unbounded" "$out/f/fifo_sizing.txt"; then ok "the replayed makespans"; else bad "no makespans"; fi
exists "$out/f/synth.yaml"
if grep -q "fifo_depths:" "$out/f/synth.yaml" && grep -Eq "^  [^ ]+\.[a-z_0-9]+: [0-9]+" "$out/f/synth.yaml"; then
  ok "synth.yaml has fifo_depths by port"; else bad "synth.yaml lacks per-port fifo_depths"; fi
check run_sized 0 "" -- "$mcpl" run --synth "$out/f/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" --threads 2
check fifo_size_sequential 0 "completed" -- "$mcpl" fifo-size --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/fs" --executor sequential --quiet
# The particle filters' graphs too.
for a in pf parts-pf; do
  check "configure_$a" 0 "synth.yaml" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --algorithm "$a" \
    --particles 16 --iterations 2 --out "$out/d_$a"
  check "fifo_size_$a" 0 "check: a real run at the sized depths completed" -- "$mcpl" fifo-size --synth "$out/d_$a/synth.yaml" \
    --runtime "$out/d_$a/runtime.yaml" --scene "$scene" --out "$out/f_$a" --threads 2 --quiet
done
check fifo_size_tiny_cap 1 "op-cap" -- "$mcpl" fifo-size --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/x" --op-cap 10 --quiet
check fifo_size_no_out 2 "out" -- "$mcpl" fifo-size --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene"
finish
