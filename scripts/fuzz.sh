#!/usr/bin/env bash
# Fuzzes one format (or all, one after another) with libFuzzer + AddressSanitizer + UBSan.
#   scripts/fuzz.sh TARGET [SECONDS]     e.g. scripts/fuzz.sh bvh 600
#   scripts/fuzz.sh all [SECONDS]        every target, SECONDS each
#   scripts/fuzz.sh "bvh npy" [SECONDS]  these targets, one after another
# Builds build-fuzz/ with clang on first use (-DGAMMA_FUZZ=ON). The working corpus grows in
# out/fuzz/TARGET/ (seeded from tests/fuzz/corpus/TARGET/); a crash, leak, timeout or
# escaped exception lands in out/fuzz/TARGET-findings/. Fix it, then copy the input to
# tests/fuzz/corpus/TARGET/crash-NAME so the default build's replay test keeps it fixed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
target=${1:?usage: scripts/fuzz.sh TARGET|all [SECONDS]}
seconds=${2:-600}
if [ ! -x build-fuzz/gamma_fuzz ]; then
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DGAMMA_FUZZ=ON
fi
cmake --build build-fuzz --target gamma_fuzz
if [ "$target" = all ]; then
  targets=$(ls tests/fuzz/corpus)
else
  targets=$target
fi
for t in $targets; do
  [ -d "tests/fuzz/corpus/$t" ] || { echo "fuzz: no target $t (see tests/fuzz/corpus/)" >&2; exit 2; }
done
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
# HDF5 and LibTorch leak on some damaged files inside their own code (tests/fuzz/README.md).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=0}
# HDF5 asks malloc for sizes read from damaged headers and handles the failure; a failed
# C++ new is still a fatal report (tests/fuzz/README.md).
export ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_may_return_null=1}
for t in $targets; do
  mkdir -p "out/fuzz/$t" "out/fuzz/$t-findings"
  echo "fuzz: $t for $seconds s (corpus out/fuzz/$t, findings out/fuzz/$t-findings)"
  # Fork mode keeps fuzzing after a finding, so one run of SECONDS collects all of them.
  GAMMA_FUZZ_TARGET=$t build-fuzz/gamma_fuzz -max_total_time="$seconds" -timeout=20 \
    -rss_limit_mb=4096 -max_len=262144 -print_final_stats=1 \
    -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
    -artifact_prefix="out/fuzz/$t-findings/" "out/fuzz/$t" "tests/fuzz/corpus/$t" \
    2>&1 | tee "out/fuzz/$t.log" | grep -E "^#[0-9]+ *(INITED|DONE)|^stat::|ERROR|SUMMARY|escaped|fuzz-[0-9]+.log" || true
done
