#!/usr/bin/env bash
# The main job on the embedded defaults: install dependencies, build, write the
# synthetic SMPL-X-format body, and populate the project's demo scene with 10 bodies of
# random gender and shape walking navmesh paths (shipped models in models/default).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build
cmake --build build -j2 --target gamma   # the main job needs only the command-line tool
build/gamma body synth --out models/synthetic
build/gamma populate --config configs/populate/demo.yaml
echo "demo: watch it with  build/gamma view out/populate/demo  (then open the printed URL);"
echo "      out/populate/demo/scene.glb opens in Blender or any glTF viewer too;"
echo "      out/populate/demo/topdown.png shows the navmesh, paths and trajectories"
