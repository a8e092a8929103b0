#!/usr/bin/env bash
# End-to-end checks of `mcpl objects`. Usage: cli_objects_test.sh path/to/mcpl outdir committed_data_objects
set -u
mcpl=$1
out=$2
committed=$3
rm -rf "$out"
mkdir -p "$out"
source "$(dirname "$0")/../cli_check.sh"

known="clamp, grey_pliers, red_pliers, longnose_pliers, screwdriver, flashlight"
check help_lists_objects 0 "objects" -- "$mcpl" --help
check objects_help_lists_tools 0 "$known" -- "$mcpl" objects --help
check objects_needs_out 2 "--out is required" -- "$mcpl" objects
check objects_all 0 "clamp: 4 parts, 3 joints" -- "$mcpl" objects --out "$out/all"
for pattern in "clamp_slide  prismatic clamp_bar -> clamp_bottom_clamp  \[0.06, 0.2\] m" \
               "grey_pliers_pivot  revolute grey_pliers_pinch_left -> grey_pliers_pinch_right  \[0, 0.5\] rad" \
               "part  screwdriver_tip  \(class screwdriver_tip\): [0-9]+ triangles" \
               "part  longnose_pliers_handle_right  \(class longnose_pliers_handle\): [0-9]+ triangles" \
               "wrote 27 files for 6 tools"; do
  if grep -Eq -- "$pattern" "$out/objects_all.log"; then ok "prints /$pattern/"; else bad "objects_all lacks /$pattern/"; fi
done
n_urdf=$(find "$out/all" -name '*.urdf' | wc -l)
n_stl=$(find "$out/all" -path '*/meshes/*.stl' | wc -l)
if [ "$n_urdf" -eq 6 ] && [ "$n_stl" -eq 20 ] && [ -s "$out/all/README.md" ]; then ok "6 URDFs, 20 meshes, a README"; else
  bad "found $n_urdf URDFs and $n_stl meshes"; fi
if grep -q 'filename="meshes/clamp_handle.stl"' "$out/all/clamp/clamp.urdf" && [ -s "$out/all/clamp/meshes/clamp_handle.stl" ]; then
  ok "mesh file names are relative to the URDF"; else bad "clamp.urdf does not name meshes/clamp_handle.stl"; fi
if diff -r "$out/all" "$committed" >"$out/diff.log" 2>&1; then ok "output is byte-identical to the committed data"; else
  bad "output differs from $committed (regenerate it)"; head -5 "$out/diff.log"; fi

check objects_subset 0 "wrote 7 files for 2 tools" -- "$mcpl" objects --out "$out/subset" --objects screwdriver,flashlight
if [ -d "$out/subset/screwdriver" ] && [ -d "$out/subset/flashlight" ] && [ ! -e "$out/subset/clamp" ]; then
  ok "subset writes only the tools asked for"; else bad "subset wrote the wrong tools"; fi
check objects_unknown 1 "mcpl: error: unknown tool 'bogus'; the known tools are: $known" -- \
  "$mcpl" objects --out "$out/bogus" --objects clamp,bogus
if [ ! -e "$out/bogus" ]; then ok "an unknown tool writes nothing"; else bad "an unknown tool still wrote $out/bogus"; fi
check objects_unwritable 1 "mcpl: error: cannot write '/proc/mcpl_nope/" -- "$mcpl" objects --out /proc/mcpl_nope --objects clamp

finish
