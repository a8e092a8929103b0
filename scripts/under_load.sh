#!/usr/bin/env bash
# Runs a command several times in a row on a busy machine: N CPU-bound processes (busy loops,
# one core's worth each) run beside it from the first run to the last, and are stopped however
# the script ends. Prints, and appends to the log, one line per run: its number, exit status,
# seconds; then how many passed.
#
#   scripts/under_load.sh [--busy N] [--times K] [--log FILE] -- COMMAND [ARGS...]
#   scripts/under_load.sh --times 5 --log out/load.log -- env CI=true scripts/test.sh
#
# The busy processes are plain shell loops (no I/O, no memory): they take CPU time from the
# command, as another program's job on a shared CI machine does.
set -uo pipefail

busy=2
times=1
log=""
usage() { echo "usage: $0 [--busy N] [--times K] [--log FILE] -- COMMAND [ARGS...]" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --busy) [ $# -ge 2 ] || usage; busy=$2; shift 2 ;;
    --times) [ $# -ge 2 ] || usage; times=$2; shift 2 ;;
    --log) [ $# -ge 2 ] || usage; log=$2; shift 2 ;;
    --) shift; break ;;
    *) usage ;;
  esac
done
[ $# -ge 1 ] || usage
case "$busy" in '' | *[!0-9]*) echo "$0: --busy must be a whole number, not '$busy'" >&2; exit 2 ;; esac
case "$times" in '' | *[!0-9]* | 0) echo "$0: --times must be a whole number >= 1, not '$times'" >&2; exit 2 ;; esac
if [ -n "$log" ]; then mkdir -p "$(dirname "$log")"; fi

pids=()
stop_load() {
  for p in "${pids[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null; done
  for p in "${pids[@]:-}"; do [ -n "$p" ] && wait "$p" 2>/dev/null; done
  pids=()
}
trap stop_load EXIT
trap 'stop_load; exit 130' INT TERM
for _ in $(seq 1 "$busy"); do
  bash -c 'while :; do :; done' &
  pids+=($!)
done

say() { echo "$*"; if [ -n "$log" ]; then echo "$*" >>"$log"; fi; }
say "under_load: $busy busy processes beside '$*', $times run(s), $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores"
passed=0
for k in $(seq 1 "$times"); do
  t0=$(date +%s)
  "$@"
  rc=$?
  t1=$(date +%s)
  [ "$rc" -eq 0 ] && passed=$((passed + 1))
  say "under_load: run $k of $times: exit $rc, $((t1 - t0)) s, load average $(cut -d' ' -f1-3 /proc/loadavg)"
done
say "under_load: $passed of $times passed"
[ "$passed" -eq "$times" ]
