#!/usr/bin/env bash
# The main job on the embedded defaults: install dependencies, build, write the
# synthetic SMPL-X-format body, and run the body-model demo.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build
cmake --build build -j2
build/gamma body synth --out models/synthetic
build/gamma body demo --config configs/body/demo.yaml
echo "demo: open out/body_demo/bodies.obj (and bodies_markers.obj) in Blender or any OBJ viewer"
