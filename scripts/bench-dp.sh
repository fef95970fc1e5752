#!/bin/sh
# Data-parallel throughput (issue 16; a benchmark, not a test): one epoch of the predictor
# and the regressor and three PPO epochs of the policy, on 1 and on 2 local ranks (--nproc),
# with the real-mocap configs (needs out/data/prepared_real from scripts/prepare-real.sh
# and build/gamma). Run it on an otherwise idle machine. Outputs go to a scratch folder;
# the figures are the trainers' own samples/s lines and the collective traffic they report.
#   scripts/bench-dp.sh            # prints one line per trainer and N
set -eu
cd "$(dirname "$0")/.."
G=build/gamma
T=${BENCH_DIR:-/tmp/gamma-bench-dp}
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
rm -rf "$T"
mkdir -p "$T"
[ -f out/data/prepared_real/train.h5 ] ||
  { echo "bench-dp: out/data/prepared_real/train.h5 missing (scripts/prepare-real.sh)" >&2; exit 1; }

# config KIND SRC N: a copy of SRC with absolute paths and its own output folder.
config() {
  sed "s|\.\./\.\./|$(pwd)/|g; s|^output_dir: .*|output_dir: $T/$1_$3|" "$2" > "$T/$1_$3.yaml"
  echo "$T/$1_$3.yaml"
}
for n in 1 2; do
  for spec in "predictor configs/train/predictor_2f_real.yaml" \
              "regressor configs/train/regressor_male_real.yaml"; do
    set -- $spec
    cfg=$(config "$1" "$2" $n)
    start=$(date +%s.%N)
    $G train "$1" --config "$cfg" --nproc $n --stop-after 1 --quiet > "$T/$1_$n.log" 2>&1
    end=$(date +%s.%N)
    sps=$(sed -n 's/^done: .* \([0-9.]*\) samples\/s.*/\1/p' "$T/$1_$n.log")
    dp=$(sed -n 's/^data parallel: //p' "$T/$1_$n.log")
    echo "$1 N=$n: $sps samples/s, wall $(echo "$end - $start" | bc) s ${dp:+($dp)}"
  done
  # PPO: three epochs; the figure is the mean collect + update time of epochs 2 and 3
  # (the first epoch's policy is the untrained one, and single epochs vary by 10 %).
  cfg=$(config policy configs/policy/policy_real.yaml $n)
  $G train policy --config "$cfg" --nproc $n --stop-after 3 > "$T/policy_$n.log" 2>&1
  ep=$(grep -o 'collect [0-9.]* s  update [0-9.]* s' "$T/policy_$n.log" | tail -2 |
       awk '{c += $2; u += $5} END {printf "collect %.1f s + update %.1f s = %.1f s", c/2, u/2, (c+u)/2}')
  dp=$(sed -n 's/^data parallel: //p' "$T/policy_$n.log")
  echo "policy N=$n: epochs 2-3 mean $ep ${dp:+($dp)}"
done
