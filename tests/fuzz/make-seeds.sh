#!/usr/bin/env bash
# Writes the seed inputs of the fuzz corpus (tests/fuzz/corpus/TARGET/seed-*) from the
# project's own writers: a 500-vertex synthetic body, a 4-second procedural walk, its
# prepared HDF5 primitives, a one-epoch regressor of width 8, two official-format
# torch.save files (tests/data/official), a short population in a
# 4 x 3 m room (its navmesh, GLB and AMASS npz), hand-written BVH, OBJ and npy files, and
# every shipped config behind each config loader's selector byte. Needs build/gamma and
# Debian's python3-numpy and python3-h5py. Inputs that once failed are kept beside the seeds (crash-*).
#   tests/fuzz/make-seeds.sh
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
G="$ROOT/build/gamma"
C="$ROOT/tests/fuzz/corpus"
W="$(mktemp -d)"
trap 'rm -rf "$W"' EXIT
export OPENBLAS_NUM_THREADS=1
mkdir -p "$C"/{bvh,npy,npz,amass,smplx,markers,h5,obj,navmesh,glb,checkpoint,torchsave,config}
cd "$W"

"$G" body synth --out body --vertices 500 > /dev/null
cp body/SMPLX_NEUTRAL.npz "$C/smplx/seed-neutral.npz"
cp body/markers_ssm2_67.json "$C/markers/seed-ssm2_67.json"

cat > synth.yaml <<Y
body: {model_dir: body}
markers: body/markers_ssm2_67.json
output_dir: amass
subsets: {A: 2, B: 1}
duration: 4
fps: 40
seed: 0
gender: male
workers: 1
Y
"$G" data synth --config synth.yaml > /dev/null
cp amass/A/seq_00000.npz "$C/amass/seed-walk.npz"
cat > prepare.yaml <<Y
body: {model_dir: body}
markers: body/markers_ssm2_67.json
input_dir: amass
output_dir: prepared
splits: {train: [A], val: [B]}
clip_primitives: 2
workers: 1
Y
"$G" data prepare --config prepare.yaml > /dev/null
# The first two primitives and one clip of it, in the same schema (h5py keeps the seed small).
/usr/bin/python3 - prepared/val.h5 "$C/h5/seed-val.h5" <<'PY'
import sys, h5py
src, dst = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "w")
for k, v in src.attrs.items():
    dst.attrs[k] = v
for group, keep in (("primitives", 2), ("clips", 1), ("sources", None)):
    for name, d in src[group].items():
        dst.create_dataset(group + "/" + name, data=d[...] if keep is None else d[:keep])
PY

cat > reg.yaml <<Y
data: {train: prepared/train.h5, val: prepared/val.h5}
body: {model_dir: body}
gender: male
output_dir: reg
model: {h_dim: 8, n_blocks: 1, n_recur: 1}
optim: {num_epochs: 1, num_epochs_fix: 1, save_every: 1, batch_size: 16}
Y
"$G" train regressor --config reg.yaml > /dev/null
"$G" models half --in reg/checkpoints/last.pt --out "$C/checkpoint/seed-regressor-half.pt" > /dev/null
cp reg/checkpoints/last.pt "$C/checkpoint/seed-regressor.pt"
# torch.save files: the golden fixtures of scripts/official-fixtures.py (official modules).
cp "$ROOT/tests/data/official/reader_types.ckp" "$C/torchsave/seed-types.ckp"
cp "$ROOT/tests/data/official/policy.ckp" "$C/torchsave/seed-policy.ckp"

cat > room.obj <<Y
v 0 0 0
v 4 0 0
v 4 3 0
v 0 3 0
v 2 1 0
v 2.5 1 0
v 2.5 1.5 0
v 2 1.5 0
v 2 1 0.8
v 2.5 1 0.8
v 2.5 1.5 0.8
v 2 1.5 0.8
f 1 2 3
f 1 3 4
f 5 7 6
f 5 8 7
f 9 10 11
f 9 11 12
f 5 6 10
f 5 10 9
f 6 7 11
f 6 11 10
f 7 8 12
f 7 12 11
f 8 5 9
f 8 9 12
Y
cp room.obj "$C/obj/seed-room.obj"
M="$ROOT/models/default"
cat > pop.yaml <<Y
body: {model_dir: body}
markers: body/markers_ssm2_67.json
models: {predictor_1f: $M/predictor_1f.pt, predictor_2f: $M/predictor_2f.pt,
  regressor_male: $M/regressor_male.pt, regressor_female: $M/regressor_female.pt,
  pose_prior: $M/pose_prior.pt}
policy: $M/policy.pt
scene: {mesh: room.obj, navmesh: nav.bin}
num_bodies: 1
starts: [[0.5, 0.5]]
goals: [[3.5, 2.5]]
max_seconds: 1
output_dir: pop
Y
"$G" populate --quiet --config pop.yaml > /dev/null
cp nav.bin "$C/navmesh/seed-room.bin"
cp pop/scene.glb "$C/glb/seed-population.glb"
cp pop/body_000.npz "$C/amass/seed-population.npz"
cp pop/body_000.npz "$C/npz/seed-population.npz"

cat > "$C/bvh/seed-three-joints.bvh" <<'Y'
HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Head
    {
      OFFSET 0 10 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 5 0
      }
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.0333333
0 90 0 0 0 0 10 0 0 0 5 0
1 90 0 5 0 0 12 0 0 0 -5 3
Y

/usr/bin/python3 - "$C" <<'PY'
import sys, numpy as np
c = sys.argv[1]
np.save(c + "/npy/seed-f32.npy", np.arange(6, dtype="<f4").reshape(2, 3))
np.save(c + "/npy/seed-i64-fortran.npy", np.asfortranarray(np.arange(6, dtype="<i8").reshape(3, 2)))
np.save(c + "/npy/seed-bool.npy", np.array([True, False]))
np.save(c + "/npy/seed-str.npy", np.array("smplx"))
np.savez(c + "/npz/seed-two.npz", a=np.zeros((2, 2), "<f8"), b=np.array([1, 2], "<i4"))
np.savez_compressed(c + "/npz/seed-compressed.npz", x=np.ones(5, "<f4"))
PY

# Config seeds: the selector byte of each loader (targets.cpp) before every shipped config
# of that command's folder.
sel() {  # sel BYTE FILE NAME
  { printf "\\$(printf '%03o' "$1")"; cat "$2"; } > "$C/config/seed-$3"
}
for f in "$ROOT"/configs/generate/*.yaml; do sel 0 "$f" "generate-$(basename "$f")"; done
for f in "$ROOT"/configs/populate/*.yaml; do sel 1 "$f" "populate-$(basename "$f")"; done
for f in "$ROOT"/configs/evaluate/scene*.yaml; do sel 2 "$f" "evaluate-$(basename "$f")"; done
for f in "$ROOT"/configs/evaluate/control*.yaml; do sel 3 "$f" "evaluate-$(basename "$f")"; done
for f in "$ROOT"/configs/evaluate/realism*.yaml; do sel 4 "$f" "evaluate-$(basename "$f")"; done
for f in "$ROOT"/configs/train/predictor*.yaml; do sel 5 "$f" "train-$(basename "$f")"; done
for f in "$ROOT"/configs/train/regressor*.yaml; do sel 6 "$f" "train-$(basename "$f")"; done
for f in "$ROOT"/configs/train/poseprior*.yaml; do sel 7 "$f" "train-$(basename "$f")"; done
for f in "$ROOT"/configs/policy/*.yaml; do sel 8 "$f" "policy-$(basename "$f")"; done
for f in "$ROOT"/configs/data/synth*.yaml; do sel 9 "$f" "data-$(basename "$f")"; done
for f in "$ROOT"/configs/data/prepare*.yaml; do sel 10 "$f" "data-$(basename "$f")"; done
for f in "$ROOT"/configs/body/*.yaml; do [ -f "$f" ] && sel 11 "$f" "body-$(basename "$f")"; done
for f in "$ROOT"/configs/skeletons/*.yaml; do [ -f "$f" ] && sel 12 "$f" "skeleton-$(basename "$f")"; done
du -sh "$C"
