#!/usr/bin/env bash
# Simulates a project written by `mcpl lower` without Vitis (docs/lowering.md):
#   scripts/csim.sh DIR [--concurrent] [--record FILE]
#
#  1. compiles DIR/src/region.cpp as an HLS front end would read it (C++14, no exceptions, no
#     RTTI) against mcpl's own hls_stream.h and ap_fixed.h (DIR/sim);
#  2. checks the region's object file for allocation: a reference to operator new or delete,
#     malloc, calloc, realloc or free fails here, where synthesis would fail later;
#  3. builds the testbench (DIR/tb) and runs it on the recorded CPU run (DIR/tb/record.bin, or
#     FILE): C simulation by default (the processes called in turn, unbounded streams), or with
#     --concurrent every process on its own thread and every stream bounded at its depth, which
#     reports a deadlock (process, stream, FULL or EMPTY) as co-simulation would hang on it.
# Exit status: 0 when every output equals the recording bit for bit, 1 otherwise, 2 on usage.
set -euo pipefail

usage() { echo "usage: scripts/csim.sh DIR [--concurrent] [--record FILE]" >&2; exit 2; }
[ $# -ge 1 ] || usage
dir=$1; shift
mode=sequential
record=""
while [ $# -gt 0 ]; do
  case "$1" in
    --concurrent) mode=concurrent ;;
    --record) [ $# -ge 2 ] || usage; record=$2; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "csim: unknown option '$1'" >&2; usage ;;
  esac
  shift
done
if [ ! -f "$dir/src/region.cpp" ] || [ ! -f "$dir/tb/tb.cpp" ]; then
  echo "csim: $dir is not a project of mcpl lower (no src/region.cpp or tb/tb.cpp)" >&2
  exit 1
fi
dir=$(cd "$dir" && pwd)
[ -n "$record" ] || record="$dir/tb/record.bin"
[ -f "$record" ] || { echo "csim: $record: no recording (make one: mcpl run ... --record $dir/tb)" >&2; exit 1; }
record=$(cd "$(dirname "$record")" && pwd)/$(basename "$record")

# The recording's number formats (its manifest): the region is built in the same.
numeric=fixed
if [ -f "$record.json" ]; then
  numeric=$(sed -n 's/^ *"numeric": *"\([a-z]*\)".*/\1/p' "$record.json" | head -1)
fi
case "$numeric" in
  double) define=(-DMCPL_NUMERIC_DOUBLE) ;;
  float) define=(-DMCPL_NUMERIC_FLOAT) ;;
  fixed|"") numeric=fixed; define=() ;;
  *) echo "csim: $record.json: unknown numeric '$numeric'" >&2; exit 1 ;;
esac

cxx=${CXX:-g++}
out="$dir/csim/$numeric"
mkdir -p "$out"
inc=(-I"$dir/sim" -I"$dir/include" -I"$dir/src")
flags=(-std=c++14 -O2 -Wall -Wextra -Wno-unknown-pragmas -Wno-unused-parameter "${define[@]}")

# Recompile only what changed: the project is written anew by every lowering.
stale() { [ ! -f "$1" ] || [ -n "$(find "$dir/src" "$dir/include" "$dir/sim" "$dir/tb" -newer "$1" -name '*.h*' -o -newer "$1" -name '*.cpp' | head -1)" ]; }

echo "csim: compiling the region in $numeric (C++14, -fno-exceptions -fno-rtti)"
if stale "$out/region.o"; then
  "$cxx" "${flags[@]}" -fno-exceptions -fno-rtti "${inc[@]}" -c "$dir/src/region.cpp" -o "$out/region.o"
fi

# The allocation check: undefined symbols of the region's object.
alloc=$(nm -C --undefined-only "$out/region.o" | grep -E ' (operator new|operator delete|malloc|calloc|realloc|free|posix_memalign|aligned_alloc)\b' || true)
if [ -n "$alloc" ]; then
  echo "csim: the region allocates memory (not synthesisable):" >&2
  echo "$alloc" >&2
  exit 1
fi
echo "csim: no operator new, malloc or free in the region"

echo "csim: building the testbench"
if stale "$out/tb.o"; then "$cxx" "${flags[@]}" "${inc[@]}" -c "$dir/tb/tb.cpp" -o "$out/tb.o"; fi
if stale "$out/hls_sim.o"; then "$cxx" -std=c++17 -O2 -Wall "${inc[@]}" -c "$dir/sim/hls_sim.cpp" -o "$out/hls_sim.o"; fi
"$cxx" "$out/region.o" "$out/tb.o" "$out/hls_sim.o" -pthread -o "$out/tb"

echo "csim: running ($mode simulation) on $record"
cd "$dir"
MCPL_HLS_SIM=$mode "$out/tb" "$record"
