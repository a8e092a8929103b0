#!/usr/bin/env bash
# Usage: cli_test.sh path/to/mcpl outdir
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"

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
for f in p.json t.json g.dot g.svg; do exists "$out/$f"; done
check example_json 0 '"output_hash"' -- "$mcpl" example --json --frames 10 --particles 32 --work 2 --executor sequential
# The same seed on both executors prints the same hash.
h1=$("$mcpl" example --json --frames 10 --particles 32 --work 2 --executor sequential 2>/dev/null | grep '"output_hash"')
h2=$("$mcpl" example --json --frames 10 --particles 32 --work 2 --executor tbb --threads 2 --replicas 3 2>/dev/null | grep '"output_hash"')
if [ -n "$h1" ] && [ "$h1" = "$h2" ]; then ok "same hash on both executors"; else bad "hashes differ: '$h1' vs '$h2'"; fi

finish
