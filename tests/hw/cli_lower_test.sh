#!/usr/bin/env bash
# End-to-end checks of `mcpl lower` and scripts/csim.sh: designs of NBP (a clamp, a pliers, 8
# raster cores and 2 pairwise cores, every stream at depth 1), both particle filters and an
# object of our own (a URDF with three parts and its meshes written here) are lowered in the
# paper's fixed point, and both simulations of each must give the CPU's fixed-point run's outputs
# bit for bit; one design in double and in float too; then the bad inputs.
# Usage: cli_lower_test.sh MCPL SOURCE_DIR OUTDIR
source "$(dirname "$0")/../cli_check.sh"
cli_args "$@"
csim="$src/scripts/csim.sh"
ann="$src/data/scenes/annotations"

# lower_and_simulate NAME URDF ALGORITHM SCENE [configure options...]; $numeric: the recording's
# formats (fixed unless set).
lower_and_simulate() {
  local name=$1 urdf=$2 algorithm=$3 scene=$4
  shift 4
  check "$name.configure" 0 "synth.yaml" -- "$mcpl" configure --urdf "$urdf" --algorithm "$algorithm" --particles 16 --iterations 3 \
    --out "$out/$name" "$@"
  check "$name.lower" 0 "recorded: 3 calls of the CPU run in ${numeric:-fixed}" -- "$mcpl" lower --synth "$out/$name/synth.yaml" \
    --runtime "$out/$name/runtime.yaml" --scene "$scene" --out "$out/$name.prj" --quiet --numeric "${numeric:-fixed}"
  check "$name.csim" 0 "tb: PASS: 3 calls" -- "$csim" "$out/$name.prj"
  check "$name.concurrent" 0 "tb: PASS: 3 calls" -- "$csim" "$out/$name.prj" --concurrent
}

lower_and_simulate clamp_nbp "$src/data/objects/clamp/clamp.urdf" nbp "$ann/clamp_0000000000_poses.yaml" --raster-cores 2
lower_and_simulate pliers_nbp "$src/data/objects/grey_pliers/grey_pliers.urdf" nbp "$ann/grey_pliers_0000000000_poses.yaml" --raster-cores 2
lower_and_simulate clamp_pf "$src/data/objects/clamp/clamp.urdf" pf "$ann/clamp_0000000000_poses.yaml" --raster-cores 4
lower_and_simulate clamp_parts_pf "$src/data/objects/clamp/clamp.urdf" parts-pf "$ann/clamp_0000000000_poses.yaml" --raster-cores 1
lower_and_simulate clamp_8x2 "$src/data/objects/clamp/clamp.urdf" nbp "$ann/clamp_0000000000_poses.yaml" --raster-cores 8 --pairwise-cores 2
numeric=double lower_and_simulate clamp_double "$src/data/objects/clamp/clamp.urdf" nbp "$ann/clamp_0000000000_poses.yaml" --raster-cores 2
numeric=float lower_and_simulate screwdriver_float "$src/data/objects/screwdriver/screwdriver.urdf" pf "$ann/screwdriver_0000000000_poses.yaml" --raster-cores 3
check double_tcl 0 "MCPL_NUMERIC_DOUBLE" -- grep -m1 "set cflags" "$out/clamp_double.prj/run_hls.tcl"
check fixed_tcl 1 "" -- grep -q "MCPL_NUMERIC" "$out/clamp_nbp.prj/run_hls.tcl"
check fixed_sizes 0 "Numbers<ap_fixed<16,4>, float, ap_fixed<16,4>, ap_fixed<48,20>, ap_ufixed<12,2> >" -- grep -m1 "Numbers<ap_fixed" "$out/clamp_nbp.prj/src/sizes.h"
# The design has 8 raster cores per unary unit and 2 pairwise cores per stream with neighbours.
check clamp_8x2.cores 0 "belief_unary/7\"" -- grep -m1 "belief_unary/7\"" "$out/clamp_8x2.prj/region.json"
check clamp_8x2.pairwise 0 "pairwise_core/1\"" -- grep -m1 "pairwise_core/1\"" "$out/clamp_8x2.prj/region.json"
check clamp_8x2.pragma 0 "#pragma HLS DATAFLOW" -- grep -m1 "#pragma HLS DATAFLOW" "$out/clamp_8x2.prj/src/region.cpp"

# Every stream at depth 1: the region needs no depth to run (each process is one token in, one
# out, but the message memories and resamplers, whose bursts end in memory).
cp -r "$out/clamp_nbp" "$out/depth1"
sed -i 's/^  default: .*/  default: 1/' "$out/depth1/synth.yaml"
check depth1.lower 0 "recorded" -- "$mcpl" lower --synth "$out/depth1/synth.yaml" --runtime "$out/depth1/runtime.yaml" \
  --scene "$ann/clamp_0000000000_poses.yaml" --out "$out/depth1.prj" --quiet
check depth1.pragmas 0 "depth=1$" -- grep -m1 "STREAM variable=.*_mu depth=1$" "$out/depth1.prj/src/region.cpp"
check depth1.concurrent 0 "tb: PASS" -- "$csim" "$out/depth1.prj" --concurrent

# An object that is not one of the six: three parts (a base, an arm on a hinge, a slider on the
# arm), binary-free ASCII STL boxes written here.
box() {  # box FILE SX SY SZ: an axis-aligned box centred at the origin, outward triangles
  local f=$1 x=$2 y=$3 z=$4
  awk -v x="$x" -v y="$y" -v z="$z" 'BEGIN {
    hx = x / 2; hy = y / 2; hz = z / 2
    split("-1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1", v, " ")
    split("1 3 2 1 4 3 5 6 7 5 7 8 1 2 6 1 6 5 2 3 7 2 7 6 3 4 8 3 8 7 4 1 5 4 5 8", t, " ")
    print "solid box"
    for (k = 0; k < 12; ++k) {
      print " facet normal 0 0 0"; print "  outer loop"
      for (j = 1; j <= 3; ++j) { i = t[3 * k + j]; printf "   vertex %g %g %g\n", v[3 * i - 2] * hx, v[3 * i - 1] * hy, v[3 * i] * hz }
      print "  endloop"; print " endfacet"
    }
    print "endsolid box" }' >"$f"
}
mkdir -p "$out/arm/meshes"
box "$out/arm/meshes/base.stl" 0.08 0.06 0.02
box "$out/arm/meshes/arm.stl" 0.10 0.02 0.02
box "$out/arm/meshes/slider.stl" 0.03 0.03 0.03
cat >"$out/arm/arm.urdf" <<'URDF'
<robot name="test_arm">
  <link name="base"><visual><geometry><mesh filename="meshes/base.stl"/></geometry></visual></link>
  <link name="arm"><visual><origin xyz="0.05 0 0"/><geometry><mesh filename="meshes/arm.stl"/></geometry></visual></link>
  <link name="slider"><visual><geometry><mesh filename="meshes/slider.stl"/></geometry></visual></link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0.04 0 0.02"/>
    <axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="arm"/><child link="slider"/><origin xyz="0.03 0 0.02"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.05" effort="1" velocity="1"/></joint>
</robot>
URDF
check arm.dataset 0 "wrote 1 frames" -- "$mcpl" dataset --out "$out/arm_set" --urdf "$out/arm/arm.urdf" --scenes 1 --seed 3 --objects-dir "$src/data/objects"
lower_and_simulate arm_nbp "$out/arm/arm.urdf" nbp "$out/arm_set/annotations/test_arm_0000000000_poses.yaml" --raster-cores 2

# Bad input: one clear message, exit 1, nothing written.
cp -r "$out/clamp_nbp" "$out/bad_format"
sed -i 's/pose: .*/pose: ap_fixed<0,2>/' "$out/bad_format/synth.yaml"
check bad_format 1 "number_formats.pose.*ap_fixed<0,2>.*width" -- "$mcpl" lower --synth "$out/bad_format/synth.yaml" \
  --runtime "$out/bad_format/runtime.yaml" --scene "$ann/clamp_0000000000_poses.yaml" --out "$out/bad_format.prj"
cp -r "$out/clamp_nbp" "$out/bad_depth"
sed -i 's/^  default: .*/  default: 0/' "$out/bad_depth/synth.yaml"
check bad_depth 1 "fifo_depths.default.*0" -- "$mcpl" lower --synth "$out/bad_depth/synth.yaml" --runtime "$out/bad_depth/runtime.yaml" \
  --scene "$ann/clamp_0000000000_poses.yaml" --out "$out/bad_depth.prj"
# Formats this build's CPU loop does not run: lowered with a double recording, refused in fixed.
cp -r "$out/clamp_nbp" "$out/wide"
sed -i 's/pose: .*/pose: ap_fixed<20,6>/' "$out/wide/synth.yaml"
check wide_fixed 1 "number_formats.pose.*ap_fixed<20,6>.*--numeric double" -- "$mcpl" lower --synth "$out/wide/synth.yaml" \
  --runtime "$out/wide/runtime.yaml" --scene "$ann/clamp_0000000000_poses.yaml" --out "$out/wide.prj"
check wide_double 0 "in double" -- "$mcpl" lower --synth "$out/wide/synth.yaml" --runtime "$out/wide/runtime.yaml" \
  --scene "$ann/clamp_0000000000_poses.yaml" --out "$out/wide.prj" --numeric double
check wide_sizes 0 "ap_fixed<20,6>" -- grep -m1 "Numbers<ap_fixed" "$out/wide.prj/src/sizes.h"
touch "$out/a_file"
check out_is_file 1 "a_file: exists and is not a folder" -- "$mcpl" lower --synth "$out/clamp_nbp/synth.yaml" \
  --runtime "$out/clamp_nbp/runtime.yaml" --scene "$ann/clamp_0000000000_poses.yaml" --out "$out/a_file"
mkdir -p "$out/someone_elses" && echo "keep me" >"$out/someone_elses/notes.txt"
check out_not_a_project 1 "not a lowered project" -- "$mcpl" lower --synth "$out/clamp_nbp/synth.yaml" \
  --runtime "$out/clamp_nbp/runtime.yaml" --scene "$ann/clamp_0000000000_poses.yaml" --out "$out/someone_elses"
exists "$out/someone_elses/notes.txt"
# Lowering onto an existing project replaces it, and leaves nothing beside it; without --scene
# the recording is made on a frame rendered of the object, and simulates as well.
check relower 0 "recorded: 3 calls .* on 'clamp_rendered'" -- "$mcpl" lower --synth "$out/clamp_pf/synth.yaml" --runtime "$out/clamp_pf/runtime.yaml" \
  --out "$out/clamp_pf.prj" --quiet
check relower_csim 0 "tb: PASS" -- "$csim" "$out/clamp_pf.prj"
if ls -d "$out"/*.old-* >/dev/null 2>&1; then bad "a lowering left the old project beside the new"; else ok "no old project left"; fi
if ls -d "$out"/*.partial-* >/dev/null 2>&1; then bad "a failed lowering left a partial folder"; else ok "no partial folder left"; fi
for p in bad_format.prj bad_depth.prj; do if [ -e "$out/$p" ]; then bad "$p written"; else ok "$p not written"; fi; done
check csim_not_a_project 1 "not a project of mcpl lower" -- "$csim" "$out/someone_elses"
check csim_usage 2 "usage" -- "$csim" "$out/clamp_nbp.prj" --fast
# A recording that differs in one bit: the first difference is named, exit 1.
cp "$out/clamp_nbp.prj/tb/record.bin" "$out/flipped.bin"
python3 - "$out/flipped.bin" <<'PY'
import struct, sys
d = bytearray(open(sys.argv[1], 'rb').read()); i = 8
while i < len(d):
    (l,) = struct.unpack_from('<I', d, i); name = d[i + 4:i + 4 + l].decode(); i += 4 + l
    (n,) = struct.unpack_from('<Q', d, i); i += 8
    if name == 'call2.n0.belief_out': d[i + 70] ^= 1
    i += n
open(sys.argv[1], 'wb').write(d)
PY
check csim_difference 1 "first difference: call 2, .*belief_out\[1\]" -- "$csim" "$out/clamp_nbp.prj" --record "$out/flipped.bin"
rm "$out/clamp_nbp.prj/tb/record.bin"
check csim_no_record 1 "no recording" -- "$csim" "$out/clamp_nbp.prj"
# mcpl run --record writes the testbench's input for an existing project.
check run_record 0 "recorded 3 calls" -- "$mcpl" run --synth "$out/clamp_nbp/synth.yaml" --runtime "$out/clamp_nbp/runtime.yaml" \
  --scene "$ann/clamp_0000000000_poses.yaml" --record "$out/clamp_nbp.prj/tb" --numeric fixed
check csim_after_record 0 "tb: PASS" -- "$csim" "$out/clamp_nbp.prj"
# mcpl run in the formats: fixed point gives a report; the graph's artefacts need double.
check run_fixed 0 "clamp_bar" -- "$mcpl" run --synth "$out/clamp_nbp/synth.yaml" --runtime "$out/clamp_nbp/runtime.yaml" \
  --scene "$ann/clamp_0000000000_poses.yaml" --numeric fixed --quiet
check run_fixed_profile 1 "need --numeric double" -- "$mcpl" run --synth "$out/clamp_nbp/synth.yaml" --runtime "$out/clamp_nbp/runtime.yaml" \
  --scene "$ann/clamp_0000000000_poses.yaml" --numeric fixed --profile "$out/p.json"
check run_numeric_unknown 2 "numeric" -- "$mcpl" run --synth "$out/clamp_nbp/synth.yaml" --runtime "$out/clamp_nbp/runtime.yaml" \
  --scene "$ann/clamp_0000000000_poses.yaml" --numeric half

finish
