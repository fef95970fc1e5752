#!/bin/sh
# Imports the shared Bandai-Namco locomotion mocap (datasets 1 and 2, read in place, never
# copied into the repository; CC BY-NC 4.0) onto the synthetic body, once per gender, each
# clip with its own shape (betas ~ N(0, 1) from a fixed seed), then prepares the primitive
# datasets:
#   out/data/real_amass/Real{Train,Val,Test}{Male,Female}/*.npz
#   out/data/prepared_real/{train,val,test}.h5
# Style-disjoint split (no style of one split appears in another):
#   test:  dataset-2 masculine, dataset-1 proud and masculinity
#   val:   dataset-2 feminine,  dataset-1 feminine and sad
#   train: every other style (dataset-2 active, elderly, exhausted, normal; dataset-1
#          normal, happy, angry, not-confident, childish, old)
# Both genders import side by side (one process each, the two cores). Needs build/gamma.
# BANDAI1_DIR / BANDAI2_DIR override the clip folders. A finished gender folder (with its
# import_report.json) is not imported again.
set -eu
cd "$(dirname "$0")/.."
D1=${BANDAI1_DIR:-../shared/data/mocap/bandai-namco-1}
D2=${BANDAI2_DIR:-../shared/data/mocap/bandai-namco-2}
OUT=out/data/real_amass
G=build/gamma
for d in "$D1" "$D2"; do
  [ -d "$d" ] || { echo "prepare-real: no clip folder $d (set BANDAI1_DIR/BANDAI2_DIR)" >&2; exit 1; }
done
[ -f models/synthetic/SMPLX_MALE.npz ] || $G body synth --out models/synthetic

# split STYLE-PATTERNS: the clips of both datasets whose style is in the list.
clips() {
  for f in "$D1"/*.bvh "$D2"/*.bvh; do
    style=$(basename "$f" .bvh | sed 's/^dataset-[12]_[^_]*_\(.*\)_[0-9]*$/\1/')
    for s in "$@"; do [ "$style" = "$s" ] && echo "$f"; done
  done
}
TEST="masculine proud masculinity"
VAL="feminine sad"
TRAIN="active elderly exhausted normal happy angry not-confident childish old"

imp() {  # gender seed split-name styles...
  g=$1 seed=$2 name=$3
  shift 3
  dir=$OUT/$name
  [ -f "$dir/import_report.json" ] && { echo "prepare-real: $dir done, skipped"; return 0; }
  # shellcheck disable=SC2046
  $G data import-bvh --skeleton bandai --body models/synthetic --gender "$g" \
    --betas-std 1 --seed "$seed" --out "$dir.partial" $(clips "$@")
  rm -rf "$dir" && mv "$dir.partial" "$dir"
}
gender_all() {  # gender seed Suffix
  imp "$1" "$2" "RealTest$3" $TEST
  imp "$1" "$2" "RealVal$3" $VAL
  # shellcheck disable=SC2086
  imp "$1" "$2" "RealTrain$3" $TRAIN
}
mkdir -p out/data
gender_all male 1 Male > out/data/import_male.log 2>&1 &
pm=$!
gender_all female 2 Female > out/data/import_female.log 2>&1 &
pf=$!
st=0
wait $pm || st=1
wait $pf || st=1
tail -n 3 out/data/import_male.log out/data/import_female.log
[ $st -eq 0 ] || { echo "prepare-real: an import failed (out/data/import_*.log)" >&2; exit 1; }
$G data prepare --config configs/data/prepare_real.yaml
