#!/usr/bin/env bash
# The golden check at the official cfgs' own widths (by hand; tests/test_official.cpp runs the
# reduced-width fixtures): the official modules with random weights -> official .ckp files and
# outputs (scripts/official-fixtures.py --full), imported with `gamma models import-official`,
# run with `gamma models forward`, and the largest difference per output printed.
#   scripts/official-golden-full.sh [OUT_DIR]      (default out/official-full; needs python3-torch)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="${1:-$ROOT/out/official-full}"
GAMMA="${GAMMA:-$ROOT/build/gamma}"
PY=/usr/bin/python3

"$PY" "$ROOT/scripts/official-fixtures.py" --full "$OUT"
"$GAMMA" models import-official --cfg-dir "$OUT/cfg" --out "$OUT/gamma" \
  --predictor-1f "$OUT/predictor_1f.ckp" --predictor-2f "$OUT/combo_2f_female.ckp" \
  --regressor-male "$OUT/regressor_male.ckp" --regressor-female "$OUT/combo_2f_female.ckp" \
  --policy "$OUT/policy.ckp"
for stem in predictor_1f predictor_2f regressor_male regressor_female policy; do
  "$GAMMA" models forward --model "$OUT/gamma/$stem.pt" --input "$OUT/${stem}_in.npz" \
    --out "$OUT/${stem}_gamma.npz" >/dev/null
done
"$PY" - "$OUT" <<'EOF'
import sys, numpy as np
out = sys.argv[1]
print("| network | output | shape | max abs difference | max abs value |")
print("|---|---|---|---|---|")
for stem in ["predictor_1f", "predictor_2f", "regressor_male", "regressor_female", "policy"]:
    ref, ours = np.load(f"{out}/{stem}_out.npz"), np.load(f"{out}/{stem}_gamma.npz")
    for k in ref.files:
        d = np.abs(ours[k].astype(np.float64) - ref[k]).max()
        print(f"| {stem} | {k} | {list(ref[k].shape)} | {d:.2e} | {np.abs(ref[k]).max():.3g} |")
EOF
