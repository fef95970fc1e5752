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
echo "demo: open out/populate/demo/scene.glb in Blender or any glTF viewer;"
echo "      out/populate/demo/topdown.png shows the navmesh, paths and trajectories"
