#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the shipped default.
# Until the pose-estimation graph lands, the main job is the example graph with its profile.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
mcpl_install_packages

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMCPL_RUNTIME_ONLY=OFF -DMCPL_BUILD_BENCH=ON >/dev/null
cmake --build build -j "$jobs" --target mcpl

out=out/demo
mkdir -p "$out"
echo
echo "== mcpl example: a particle-filter tracking graph on oneTBB, 2 threads =="
build/apps/mcpl example --threads 2 --profile "$out/profile.json" --trace "$out/trace.json" \
  --dot "$out/graph.dot" --svg "$out/graph.svg"
echo
echo "demo: artefacts in $out/ (profile.json, trace.json for Perfetto, graph.svg coloured by stall)"
