#!/usr/bin/env bash
# Fuzzes mcpl's readers with clang's libFuzzer, ASan and UBSan (docs/reliability.md).
#   scripts/fuzz.sh [TARGET...] [--seconds N] [--seed S]
# TARGET: urdf, mesh, design_yaml, toolparts, bop, depth_png, gaze_csv, calibration, detections,
# panoptic_bodies, head (default: every one; fuzz/<target>.cpp says what each reads); N seconds
# each (default 60). Builds build-fuzz/ (clang, -DMCPL_FUZZ=ON), keeps each target's working
# corpus in build-fuzz/corpus/, seeded from the committed data and tests/data/fuzz/<target>/,
# and writes what it finds (crash-, timeout- over 1 s, leak-, oom-) to build-fuzz/findings/
# <target>/. Prints a line per target (executions, coverage, findings); exits non-zero when
# anything was found: fix it, then keep the input under tests/data/fuzz/<target>/, where the
# ordinary suite replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
mcpl_install_packages >/dev/null

seconds=60
seed_opt=()
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=${2:?--seconds needs a value}; shift 2 ;;
    --seed) seed_opt=(-seed="${2:?--seed needs a value}"); shift 2 ;;
    --help|-h) sed -n 2,11p "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1' (options: --seconds N --seed S)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
all=(urdf mesh design_yaml toolparts bop depth_png gaze_csv calibration detections panoptic_bodies head)
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")
for t in "${targets[@]}"; do
  case " ${all[*]} " in *" $t "*) ;; *) echo "fuzz.sh: no target '$t' (targets: ${all[*]})" >&2; exit 2 ;; esac
done
case "$seconds" in ''|*[!0-9]*) echo "fuzz.sh: --seconds wants a whole number, not '$seconds'" >&2; exit 2 ;; esac

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DMCPL_FUZZ=ON -DMCPL_BUILD_TESTS=OFF -DMCPL_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j "$jobs" --target $(printf 'fuzz_%s ' "${targets[@]}") >/dev/null

# The seeds: what the readers read in the committed data, a format byte first where the target
# takes one (fuzz/<target>.cpp).
seed() {
  local t=$1 dir=build-fuzz/corpus/$1
  mkdir -p "$dir"
  case "$t" in
    urdf) cp data/objects/*/*.urdf "$dir/" ;;
    mesh)
      for f in $(find data/objects -name '*.stl' -size -40k | head -8); do { printf '\x00'; cat "$f"; } > "$dir/$(basename "$f")"; done
      printf '\x01v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$dir/triangle.obj"
      printf '\x02ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$dir/triangle.ply"
      ;;
    design_yaml)
      build/apps/mcpl configure --urdf data/objects/clamp/clamp.urdf --out build-fuzz/seed_design >/dev/null 2>&1 || true
      if [ -f build-fuzz/seed_design/synth.yaml ]; then
        { printf '\x00'; cat build-fuzz/seed_design/synth.yaml; } > "$dir/synth.yaml"
        { printf '\x01'; cat build-fuzz/seed_design/runtime.yaml; } > "$dir/runtime.yaml"
      fi
      printf '\x00algorithm: nbp\n' > "$dir/minimal_synth.yaml"
      printf '\x01particles: 8\n' > "$dir/minimal_runtime.yaml"
      ;;
    toolparts)  # the committed annotations, their cameras made the harness's 64 x 48
      for f in data/scenes/annotations/*_poses.yaml; do
        sed 's/width: [0-9]*, height: [0-9]*/width: 64, height: 48/' "$f" > "$dir/$(basename "$f")"
      done
      ;;
    bop)  # the committed scene's files, cut to images 0 and 1
      python3 - data/scenes/bop/test/000000 "$dir/scene_images_0_1" <<'PY'
import json, sys
d, out = sys.argv[1], sys.argv[2]
cut = lambda f: {k: v for k, v in json.load(open(f"{d}/{f}")).items() if k in ("0", "1")}
open(out, "wb").write(json.dumps(cut("scene_camera.json")).encode() + b"\0" + json.dumps(cut("scene_gt.json")).encode())
PY
      ;;
  esac
}

found=0
for t in "${targets[@]}"; do
  seed "$t"
  findings=build-fuzz/findings/$t
  mkdir -p "$findings"
  # What this run finds: files newer than this mark (an earlier run's findings stay, uncounted).
  mark=build-fuzz/.run_mark_$t
  touch "$mark"
  dict=()
  [ -f "fuzz/$t.dict" ] && dict=(-dict="fuzz/$t.dict")
  log=build-fuzz/fuzz_$t.log
  kept=()
  [ -d "tests/data/fuzz/$t" ] && kept=("tests/data/fuzz/$t")
  set +e
  ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions="$(pwd)/fuzz/lsan.supp" UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "build-fuzz/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=1 -rss_limit_mb=2048 -print_final_stats=1 "${seed_opt[@]}" \
    -artifact_prefix="$findings/" "${dict[@]}" "build-fuzz/corpus/$t" "${kept[@]}" >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -E '^#[0-9]+.*(DONE|cov:)' "$log" | tail -1 | grep -o 'cov: [0-9]*' | grep -o '[0-9]*' || echo 0)
  n=$(find "$findings" -type f -newer "$mark" | wc -l)
  echo "fuzz $t: ${runs:-0} executions in ${seconds} s, coverage ${cov:-0} edges, corpus $(ls "build-fuzz/corpus/$t" | wc -l) inputs, findings $n (exit $rc; log $log)"
  if [ "$n" -gt 0 ] || [ "$rc" -ne 0 ]; then
    found=1
    grep -m3 -E 'ERROR|SUMMARY|internal error' "$log" | sed 's/^/    /' || true
    find "$findings" -type f -newer "$mark" | sed 's/^/    kept: /'
  fi
done
exit "$found"
