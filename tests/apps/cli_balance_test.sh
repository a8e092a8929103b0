#!/usr/bin/env bash
# End-to-end checks of mcpl balance on the clamp: a design with one raster core per unary unit
# is balanced (the dataflow model replicates raster stages and the time per iteration falls),
# the balanced synth.yaml runs with `mcpl run` and gives the same output hash, the desktop model
# and the particle filters' graphs run, and bad input is refused naming what is wrong.
# Usage: cli_balance_test.sh path/to/mcpl source_dir outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
scene="$src/data/scenes/annotations/clamp_0000000000_poses.yaml"
hash_of() { grep -o '"output_hash": *"[0-9a-f]*"' "$1" | grep -o '[0-9a-f]\{16\}'; }

check configure 0 "synth.yaml" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --particles 32 --iterations 3 \
  --raster-cores 1 --out "$out/d"
check balance 0 "^balanced: " -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" \
  --out "$out/b" --iterations 3 --threads 2 --budget raster_cores=4,pairwise_cores=2
for f in synth.yaml balance.txt balance.json balance.svg graph.dot; do exists "$out/b/$f"; done
if grep -Eq "^trial +stage +replicas" "$out/b/balance.txt"; then ok "the steps table"; else bad "no steps table"; fi
if grep -q "^stop: " "$out/b/balance.txt"; then ok "the stop reason"; else bad "no stop reason"; fi
if grep -q '"schema": "mcpl.balance/1"' "$out/b/balance.json"; then ok "balance.json schema"; else bad "balance.json schema"; fi
# From one raster core per stage the raster stages are the bottleneck: some get replicated,
# within the budget, and the time per iteration falls.
replicas=$(awk '/^replicas:/ { f = 1; next } /^[^ ]/ { f = 0 } f' "$out/b/synth.yaml")
if echo "$replicas" | grep -Eq '^  "?[^ ]+/(belief|message)_unary"?: [2-4]$'; then ok "synth.yaml replicates raster stages"
else bad "synth.yaml has no replicated raster stage"; sed 's/^/    /' "$out/b/synth.yaml"; fi
if echo "$replicas" | grep -Eq '_unary"?: ([5-9]|[1-9][0-9]+)$|pairwise_core"?: ([3-9]|[1-9][0-9]+)$'; then bad "a stage beyond the budget"
else ok "within the budget"; fi
speedup=$(grep -o '"speedup": *[0-9.e+-]*' "$out/b/balance.json" | grep -o '[0-9.e+-]*$')
if awk -v s="$speedup" 'BEGIN { exit !(s > 1.2) }'; then ok "time per iteration falls ($speedup x)"; else bad "speedup $speedup"; fi
if grep -q "^confirmed: the balanced design ran at" "$out/b/balance.txt"; then ok "a real run confirms the balanced design"
else bad "no confirmation run"; fi
# The decisions are taken on the kernels' declared work: a second run gives the same design.
check balance_again 0 "^balanced: " -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" \
  --out "$out/b2" --iterations 3 --threads 2 --budget raster_cores=4,pairwise_cores=2 --quiet
if cmp -s "$out/b/synth.yaml" "$out/b2/synth.yaml"; then ok "the same balanced design twice"
else bad "two runs gave different designs"; diff "$out/b/synth.yaml" "$out/b2/synth.yaml" | sed 's/^/    /'; fi
check balance_cpu 0 "^balanced: " -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" \
  --out "$out/bc" --iterations 2 --work cpu --max-runs 3 --quiet
# The balanced design runs and its results are bit-identical to the unbalanced one's.
check run_unbalanced 0 "" -- "$mcpl" run --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" --threads 2 --json --quiet
cp "$out/run_unbalanced.log" "$out/u.json"
check run_balanced 0 "" -- "$mcpl" run --synth "$out/b/synth.yaml" --runtime "$out/d/runtime.yaml" --scene "$scene" --threads 2 --json --quiet
if [ -n "$(hash_of "$out/u.json")" ] && [ "$(hash_of "$out/u.json")" = "$(hash_of "$out/run_balanced.log")" ]; then
  ok "the same output hash"; else bad "output hashes differ: $(hash_of "$out/u.json") vs $(hash_of "$out/run_balanced.log")"; fi
check balance_desktop 0 "^model: desktop" -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/bd" --iterations 2 --model desktop --max-runs 2 --quiet
check balance_target 0 "^stop: target met" -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/bt" --iterations 2 --target-ms 100000 --quiet
for a in pf parts-pf; do
  check "configure_$a" 0 "synth.yaml" -- "$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --algorithm "$a" \
    --particles 16 --iterations 2 --raster-cores 1 --out "$out/d_$a"
  check "balance_$a" 0 "^balanced: " -- "$mcpl" balance --synth "$out/d_$a/synth.yaml" --runtime "$out/d_$a/runtime.yaml" \
    --scene "$scene" --out "$out/b_$a" --iterations 2 --max-runs 3 --quiet
done
# Bad input.
check bad_budget_key 1 "unknown key 'dsp_cores'" -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/x" --budget dsp_cores=3 --quiet
check bad_budget_count 1 "whole number" -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/x" --budget raster_cores=0 --quiet
check bad_work 2 "work" -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/x" --work wall
check bad_model 2 "model" -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/x" --model fpga
sed 's|^fifo_depths:|replicas:\n  nowhere/belief_unary: 2\nfifo_depths:|' "$out/d/synth.yaml" >"$out/bad_stage.yaml"
check bad_stage 1 "replicas.nowhere/belief_unary' is not a replicable stage" -- "$mcpl" run --synth "$out/bad_stage.yaml" \
  --runtime "$out/d/runtime.yaml" --scene "$scene" --quiet
sed 's|^fifo_depths:|replicas:\n  clamp_bar->clamp_handle/belief_unary: 0\nfifo_depths:|' "$out/d/synth.yaml" >"$out/bad_count.yaml"
check bad_count 1 "replicas.clamp_bar->clamp_handle/belief_unary" -- "$mcpl" run --synth "$out/bad_count.yaml" \
  --runtime "$out/d/runtime.yaml" --scene "$scene" --quiet
touch "$out/afile"
check out_is_file 1 "not a folder" -- "$mcpl" balance --synth "$out/d/synth.yaml" --runtime "$out/d/runtime.yaml" \
  --scene "$scene" --out "$out/afile" --quiet
finish
