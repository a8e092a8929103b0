#!/usr/bin/env bash
# Ctrl-C (SIGINT) as a user presses it: a run stops at its next step with exit code 130 and one
# message, writes nothing it had not finished and leaves no temporary; a dataset interrupted
# between frames keeps whole frames only. The signal is sent once the command has shown it is
# under way (a progress line), not after a fixed time.
# Usage: cli_interrupt_test.sh path/to/mcpl source_dir outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
set -m  # job control: a background job keeps SIGINT's default, as a foreground command has it

# interrupt NAME PATTERN -- COMMAND...: runs it in the background, sends SIGINT when its output
# matches PATTERN, and records its exit code in $rc (its output in $out/NAME.log).
interrupt() {
  local name=$1 pattern=$2
  shift 3
  "$@" >"$out/$name.log" 2>&1 &
  local pid=$! waited=0
  until grep -Eq -- "$pattern" "$out/$name.log" 2>/dev/null; do
    sleep 0.1
    waited=$((waited + 1))
    if [ $waited -gt 600 ] || ! kill -0 $pid 2>/dev/null; then break; fi
  done
  kill -INT $pid 2>/dev/null
  wait $pid
  rc=$?
}

scene="$src/data/scenes/annotations/clamp_0000000000_poses.yaml"
"$mcpl" configure --urdf "$src/data/objects/clamp/clamp.urdf" --particles 64 --iterations 100000 --out "$out/long" >/dev/null

# The graph, on both executors, and the fused loop.
for how in "tbb:--threads 2" "sequential:--executor sequential" "fused:--fused"; do
  label=${how%%:*}
  interrupt "run_$label" "iteration 3/" -- "$mcpl" run --synth "$out/long/synth.yaml" --runtime "$out/long/runtime.yaml" --scene "$scene" \
    ${how#*:} --overlay "$out/$label.png" --profile "$out/$label.json"
  if [ "$rc" -eq 130 ]; then ok "run ($label) interrupted: exit 130"; else bad "run ($label) interrupted: exit $rc, expected 130"; sed 's/^/    /' "$out/run_$label.log" | tail -5; fi
  if grep -q "stopped by Ctrl-C" "$out/run_$label.log"; then ok "run ($label) says it was stopped"; else bad "run ($label): no message"; fi
  if [ ! -e "$out/$label.png" ] && [ ! -e "$out/$label.json" ]; then ok "run ($label) wrote no result it had not finished"; else bad "run ($label) left a result"; fi
done
if ls -a "$out" | grep -q '\.part'; then bad "temporaries left: $(ls -a "$out" | grep '\.part')"; else ok "no temporaries left"; fi

# A dataset stopped after its second frame: whole frames, each readable, nothing half-written.
interrupt dataset '\[2/' -- "$mcpl" dataset --out "$out/set" --objects clamp --scenes 40
if [ "$rc" -eq 130 ]; then ok "dataset interrupted: exit 130"; else bad "dataset interrupted: exit $rc"; sed 's/^/    /' "$out/dataset.log" | tail -5; fi
n=$(ls "$out/set/annotations" 2>/dev/null | grep -c '_poses.yaml$')
if [ "$n" -ge 2 ] && [ "$n" -lt 40 ]; then ok "dataset kept $n whole frames"; else bad "dataset kept $n frames"; fi
if find "$out/set" -name '.*part*' | grep -q .; then bad "dataset left temporaries"; else ok "dataset left no temporaries"; fi
for y in "$out"/set/annotations/*_poses.yaml; do
  check "frame_$(basename "$y" _poses.yaml)" 0 "" -- "$mcpl" show --scene "$y" --out "$out/show_$(basename "$y" .yaml).png"
done
finish
