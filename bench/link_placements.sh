#!/usr/bin/env bash
# Links runtime_bench from a Release build tree four times, behind 0, 16, 32 and 48 bytes of
# padding, so that every function of the benchmark and the runtime sits at another offset in
# its cache line: OUT_p0, OUT_p16, OUT_p32, OUT_p48. A difference of a few percent between two
# commits can be where the code happens to fall; compare_runtime_bench.py --placements averages
# over the four.
#
#   bench/link_placements.sh BUILD_DIR OUT     e.g. bench/link_placements.sh build /tmp/rb/rec
set -euo pipefail
build=$1
out=$2
obj=$build/bench/CMakeFiles/runtime_bench.dir/runtime_bench.cpp.o
lib=$build/runtime/libmcpl_runtime.a
[ -f "$obj" ] && [ -f "$lib" ] || { echo "link_placements: build $build's runtime_bench first" >&2; exit 1; }
mkdir -p "$(dirname "$out")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for k in 0 16 32 48; do
  # Functions are 16-byte aligned: 16 + k bytes of nops move everything after them by k mod 64.
  printf '.text\n.globl mcpl_placement_pad\nmcpl_placement_pad:\n.fill %d,1,0x90\n.section .note.GNU-stack,"",@progbits\n' \
    $((k + 16)) > "$tmp/pad.s"
  as "$tmp/pad.s" -o "$tmp/pad.o"
  "${CXX:-c++}" -O3 "$tmp/pad.o" "$obj" "$lib" -ltbb -pthread -o "${out}_p$k"
done
echo "link_placements: ${out}_p{0,16,32,48}"
