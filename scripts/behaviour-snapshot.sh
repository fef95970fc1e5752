#!/bin/sh
# A fingerprint of what gamma computes, for refactors that must not change behaviour:
# every shipped config resolved, a procedural synth + prepare, the demo population and a
# small Table 1 (random z and the shipped policy), each output's SHA-256 (timings and the
# recorded command lines left out). Compare two snapshots with diff:
#
#   scripts/behaviour-snapshot.sh out/snap/before     # on the old build
#   scripts/behaviour-snapshot.sh out/snap/after      # on the new build
#   diff -r out/snap/before out/snap/after  # nothing: behaviour unchanged
#
# GAMMA=path/to/gamma picks another binary (default build/gamma). Takes about 2 minutes.
set -eu
cd "$(dirname "$0")/.."
G=${GAMMA:-build/gamma}
[ $# -eq 1 ] || { echo "usage: $0 OUTDIR" >&2; exit 2; }
# Outputs go to one fixed scratch folder (files record their paths); the sums to OUTDIR.
S=$1
O=out/snap/work
rm -rf "$O" "$S"
mkdir -p "$O/sums" "$O/resolve" "$O/cfg" "$(dirname "$S")"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1

# 1. Every shipped config, resolved by its command's loader.
find configs -name '*.yaml' | sort | while read -r f; do
  n=$(echo "$f" | tr '/' '_')
  "$G" config resolve "$f" > "$O/resolve/$n" 2>&1 || echo "exit $?" >> "$O/resolve/$n"
done
(cd "$O/resolve" && sha256sum -- *) > "$O/sums/resolve.txt"

# 2. Procedural data and its preparation (outputs under $O).
abs=$(cd "$O" && pwd)
sed "s#output_dir: .*#output_dir: $abs/synth#" configs/data/synth_smoke.yaml > "$O/cfg/synth.yaml"
sed -e "s#input_dir: .*#input_dir: $abs/synth#" -e "s#output_dir: .*#output_dir: $abs/prepared#" \
  configs/data/prepare_smoke.yaml > "$O/cfg/prepare.yaml"
# The copies live in $O/cfg: paths relative to configs/data/ must be made absolute.
root=$(pwd)
sed -i "s#\.\./\.\./#$root/#g" "$O/cfg/synth.yaml" "$O/cfg/prepare.yaml"
"$G" data synth --config "$O/cfg/synth.yaml" > /dev/null
"$G" data prepare --config "$O/cfg/prepare.yaml" > /dev/null
(cd "$O" && find synth prepared -type f ! -name '*.yaml' ! -name '*.json' | sort | xargs sha256sum) \
  > "$O/sums/data.txt"

# 3. The demo population (seed 0 of configs/populate/demo.yaml).
sed -e "s#output_dir: .*#output_dir: $abs/populate#" -e "s#^  navmesh: .*#  navmesh: $abs/demo.navmesh#" \
  -e "s#\.\./\.\./#$root/#g" -e "s# \.\./# $root/configs/#g" configs/populate/demo.yaml > "$O/cfg/populate.yaml"
"$G" populate --config "$O/cfg/populate.yaml" --quiet > /dev/null
(cd "$O/populate" && sha256sum summary.csv body_*.npz body_*_primitives.h5 topdown.png) > "$O/sums/populate.txt"

# 4. Table 1 on 8 pairs: random z and the shipped policy.
cat > "$O/cfg/control.yaml" <<EOF
body: {model_dir: $root/models/synthetic}
models:
  predictor_1f: $root/models/default/predictor_1f.pt
  predictor_2f: $root/models/default/predictor_2f.pt
  regressor_male: $root/models/default/regressor_male.pt
  regressor_female: $root/models/default/regressor_female.pt
  pose_prior: $root/models/default/pose_prior.pt
env: {goal_min: 1.0, goal_max: 4.0, goal_thresh: 0.75, max_depth: 12, clones: 2, episodes: 4}
seed: 3
output_dir: $abs/control
rows:
  - {name: random z, latent: gaussian}
  - {name: policy, policy: $root/models/default/policy.pt}
  - {name: policy + top 1, policy: $root/models/default/policy.pt, keep: 1}
EOF
"$G" evaluate control --config "$O/cfg/control.yaml" --quiet > /dev/null
# The last column is the wall time.
(cd "$O/control" && sed 's/,[^,]*$//' table1.csv | sha256sum) > "$O/sums/control.txt"
cp -r "$O/sums" "$S"
echo "behaviour-snapshot: $(cat "$S"/*.txt | wc -l) fingerprints in $S"
