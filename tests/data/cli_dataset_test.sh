#!/usr/bin/env bash
# End-to-end checks of `mcpl dataset` and `mcpl show`. Usage: cli_dataset_test.sh MCPL OUTDIR SOURCE_DIR
set -u
mcpl=$1
out=$2
src=$3
rm -rf "$out"
mkdir -p "$out"
source "$(dirname "$0")/../cli_check.sh"

objs="$src/data/objects"
check dataset 0 "wrote 2 frames" -- "$mcpl" dataset --out "$out/set" --objects clamp,screwdriver --scenes 1 --seed 4 --objects-dir "$objs"
check dataset_progress 0 "\[2/2\] screwdriver_0000000000" -- "$mcpl" dataset --out "$out/set2" --objects clamp,screwdriver --scenes 1 --seed 4 --objects-dir "$objs"
for f in images/test/clamp_0000000000_rgb.png images/test/clamp_0000000000_depth.png annotations/clamp_0000000000_poses.yaml \
         annotations/clamp_0000000000_labels.png bop/test/000000/scene_gt.json bop/test/000000/scene_camera.json labels.txt; do
  exists "$out/set/$f"
done
if diff -r "$out/set" "$out/set2" >/dev/null; then ok "same seed, same bytes"; else bad "the same seed gave different files"; fi
check dataset_unknown 1 "unknown object 'hammer'.*clamp" -- "$mcpl" dataset --out "$out/x" --objects hammer --objects-dir "$objs"
check dataset_zero 2 "scenes" -- "$mcpl" dataset --out "$out/x" --scenes 0 --objects-dir "$objs"
check dataset_no_urdf 2 "nope.urdf" -- "$mcpl" dataset --out "$out/x" --urdf "$out/nope.urdf" --objects-dir "$objs"
check dataset_no_tools 1 "generate them with 'mcpl objects" -- "$mcpl" dataset --out "$out/x" --objects-dir "$out/empty"
# A URDF of the user's own: two boxes joined by a revolute joint.
cat >"$out/hinge.urdf" <<'URDF'
<?xml version="1.0"?>
<robot name="hinge">
  <link name="leaf_a"><visual><geometry><box size="0.12 0.05 0.01"/></geometry></visual></link>
  <link name="leaf_b"><visual><origin xyz="0.06 0 0"/><geometry><box size="0.12 0.05 0.01"/></geometry></visual></link>
  <joint name="hinge_joint" type="revolute"><parent link="leaf_a"/><child link="leaf_b"/><origin xyz="0.06 0 0"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.6" effort="1" velocity="1"/></joint>
</robot>
URDF
check dataset_urdf 0 "wrote 1 frames" -- "$mcpl" dataset --out "$out/own" --urdf "$out/hinge.urdf" --scenes 1 --objects-dir "$objs"
exists "$out/own/annotations/hinge_0000000000_poses.yaml"
# A malformed URDF is named.
printf '<robot name="bad"><link name="a">' >"$out/bad.urdf"
check dataset_bad_urdf 1 "bad.urdf" -- "$mcpl" dataset --out "$out/x" --urdf "$out/bad.urdf" --objects-dir "$objs"

check model 0 "clamp_slide" -- "$mcpl" model --urdf "$objs/clamp/clamp.urdf"
check model_bad 1 "bad.urdf" -- "$mcpl" model --urdf "$out/bad.urdf"
check model_budget 0 "clamp_handle" -- "$mcpl" model --urdf "$objs/clamp/clamp.urdf" --triangle-budget 500
check show 0 "drew [0-9]+ parts of clamp_0000000000" -- "$mcpl" show --scene "$out/set/images/test/clamp_0000000000_rgb.png" --out "$out/show.png"
exists "$out/show.png"
check show_wire 0 "drew" -- "$mcpl" show --scene "$out/set/annotations/screwdriver_0000000000_poses.yaml" --style wireframe --depth --out "$out/wire.png"
exists "$out/wire.png"
check show_own 0 "drew" -- "$mcpl" show --scene "$out/own/images/test/hinge_0000000000" --out "$out/own.png"
check show_missing 1 "no such file" -- "$mcpl" show --scene "$out/set/images/test/nothing_0000000000" --out "$out/n.png"
cp "$out/set/images/test/clamp_0000000000_depth.png" "$out/keep.png"
head -c 100 "$out/keep.png" >"$out/set/images/test/clamp_0000000000_depth.png"
check show_corrupt 1 "clamp_0000000000_depth.png: a PNG cut short \\(100 bytes and no IEND chunk at its end\\)" -- "$mcpl" show --scene "$out/set/images/test/clamp_0000000000" --out "$out/c.png"
# Whole, but its image data overwritten: libpng's own line, then ours.
{ head -c 100 "$out/keep.png"; head -c 4000 /dev/zero; tail -c 12 "$out/keep.png"; } >"$out/set/images/test/clamp_0000000000_depth.png"
check show_corrupt_inside 1 "clamp_0000000000_depth.png: not a readable PNG image" -- "$mcpl" show --scene "$out/set/images/test/clamp_0000000000" --out "$out/c.png"
check show_bad_style 2 "style" -- "$mcpl" show --scene "$out/set/images/test/screwdriver_0000000000" --style sketch --out "$out/s.png"

finish
