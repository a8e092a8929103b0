#!/usr/bin/env bash
# Usage: cli_test.sh path/to/mcpl outdir
set -u
mcpl=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
pass=0
fail=0
check() {  # check NAME EXPECTED_EXIT PATTERN -- command...
  local name=$1 want=$2 pattern=$3
  shift 4
  local log="$out/$name.log"
  "$@" >"$log" 2>&1
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL $name: exit $got, expected $want"; sed 's/^/    /' "$log" | head -20; fail=$((fail + 1)); return
  fi
  if [ -n "$pattern" ] && ! grep -Eq -- "$pattern" "$log"; then
    echo "FAIL $name: output lacks /$pattern/"; sed 's/^/    /' "$log" | head -20; fail=$((fail + 1)); return
  fi
  echo "ok   $name"; pass=$((pass + 1))
}

check help 0 "Subcommands:" -- "$mcpl" --help
check version 0 "^mcpl [0-9]+\.[0-9]+\.[0-9]+" -- "$mcpl" version
check no_subcommand 2 "error" -- "$mcpl"
check unknown_subcommand 2 "error" -- "$mcpl" frobnicate
check example_bad_executor 2 "executor" -- "$mcpl" example --executor gpu
check example_zero_particles 2 "particles" -- "$mcpl" example --particles 0
check example_not_a_number 2 "threads" -- "$mcpl" example --threads many
check example_unwritable 1 "cannot write '/proc/nope/p.json'" -- "$mcpl" example --frames 3 --particles 16 --work 1 --profile /proc/nope/p.json
check example_run 0 "tracking RMSE over 20 frames" -- "$mcpl" example --frames 20 --particles 64 --work 5 --threads 2 \
  --profile "$out/p.json" --trace "$out/t.json" --dot "$out/g.dot" --svg "$out/g.svg"
for f in p.json t.json g.dot g.svg; do
  if [ -s "$out/$f" ]; then echo "ok   artefact $f"; pass=$((pass + 1)); else echo "FAIL artefact $f missing"; fail=$((fail + 1)); fi
done
check example_json 0 '"output_hash"' -- "$mcpl" example --json --frames 10 --particles 32 --work 2 --executor sequential
# The same seed on both executors prints the same hash.
h1=$("$mcpl" example --json --frames 10 --particles 32 --work 2 --executor sequential 2>/dev/null | grep '"output_hash"')
h2=$("$mcpl" example --json --frames 10 --particles 32 --work 2 --executor tbb --threads 2 --replicas 3 2>/dev/null | grep '"output_hash"')
if [ -n "$h1" ] && [ "$h1" = "$h2" ]; then echo "ok   same hash on both executors"; pass=$((pass + 1)); else
  echo "FAIL hashes differ: '$h1' vs '$h2'"; fail=$((fail + 1)); fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
