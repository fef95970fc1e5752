#!/bin/sh
# Imports the shared Bandai-Namco locomotion clips (read in place, never copied into the
# repository) onto the synthetic male body and prepares them into primitive datasets:
#   out/data/bandai_amass/{BandaiTrain,BandaiVal,BandaiTest}/*.npz
#   out/data/prepared_bandai/{train,val,test}.h5
# Split by style: proud = test, sad = validation, the other eight styles = training.
# Needs a built tree (build/gamma). BANDAI_DIR overrides the clip folder.
set -eu
cd "$(dirname "$0")/.."
SRC=${BANDAI_DIR:-../shared/data/mocap/bandai-namco-1}
OUT=out/data/bandai_amass
G=build/gamma
[ -f models/synthetic/SMPLX_MALE.npz ] || $G body synth --out models/synthetic
[ -d "$SRC" ] || { echo "prepare-bandai: no clip folder $SRC (set BANDAI_DIR)" >&2; exit 1; }
imp() { $G data import-bvh --skeleton bandai --body models/synthetic --gender male --out "$@"; }
imp $OUT/BandaiTest "$SRC"/*_proud_*.bvh
imp $OUT/BandaiVal "$SRC"/*_sad_*.bvh
TRAIN=$(ls "$SRC"/*.bvh | grep -v -e _proud_ -e _sad_)
# shellcheck disable=SC2086
imp $OUT/BandaiTrain $TRAIN
$G data prepare --config configs/data/prepare_bandai.yaml
