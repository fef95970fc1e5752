#!/bin/sh
# Ablation of the official-PPO changes of issue 14 on the near-goal recipe
# (configs/policy/policy_near.yaml: goals 1-2 m, 12 primitives, 12 epochs, shipped models):
#   official   every clone runs the whole horizon, advantages per (rollout, step), L = 10
#   old        clones stop at the goal, pool-wide advantages, L = 20 (the earlier rule)
#   no-trunc   change 1 only (no truncation), pool-wide advantages
#   per-step   change 2 only (per-step advantages), clones stop at the goal
# for the seeds given (default 3 4), each evaluated by configs/evaluate/control_near.yaml
# (48 held-out pairs x 16 clones). Results: out/ablate_ppo/summary.csv. Needs build/gamma.
set -eu
cd "$(dirname "$0")/.."
G=build/gamma
O=out/ablate_ppo
mkdir -p $O
SEEDS=${*:-3 4}
echo "variant,seed,discount,method,steps,success_rate,avg_dist_m,contact_score,pairs,seconds" > $O/summary.csv.tmp
for disc in 0.5 0.99; do
for seed in $SEEDS; do
  for v in official old no-trunc per-step; do
    case $v in
      official) stop=false norm=per_step L=10 ;;
      old) stop=true norm=pool L=20 ;;
      no-trunc) stop=false norm=pool L=10 ;;
      per-step) stop=true norm=per_step L=10 ;;
    esac
    d=$O/$v-s$seed-g$disc
    mkdir -p $d
    sed -e "s#^output_dir:.*#output_dir: ../../$d/pol#" -e "s#^  seed: .*#  seed: $seed#" \
        -e "s#^  discount: .*#  discount: $disc#" \
        -e "s#^ppo:#ppo:\n  stop_at_goal: $stop\n  advantage_norm: $norm#" \
        -e "s#^env:#env:\n  bonus_range: $L#" configs/policy/policy_near.yaml > configs/policy/.ablate.yaml
    $G train policy --config configs/policy/.ablate.yaml --quiet
    sed -e "s#^output_dir:.*#output_dir: ../../$d/eval#" -e '/^rows:/,$d' configs/evaluate/control_near.yaml > configs/evaluate/.ablate.yaml
    printf 'rows:\n  - name: %s\n    policy: ../../%s/pol/checkpoints/last.pt\n' "$v" "$d" >> configs/evaluate/.ablate.yaml
    $G evaluate control --config configs/evaluate/.ablate.yaml > $d/eval.log 2>&1
    row=$(tail -n 1 $d/eval/table1.csv)
    echo "$v,$seed,$disc,$row" >> $O/summary.csv.tmp
    echo "$v seed $seed discount $disc: $row"
  done
done
done
rm -f configs/policy/.ablate.yaml configs/evaluate/.ablate.yaml
mv $O/summary.csv.tmp $O/summary.csv
