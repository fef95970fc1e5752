#!/usr/bin/env bash
# Builds the tests with AddressSanitizer + UBSan (GCC, build-asan/) and runs them in one
# process: by default the fast subset (every test but the trainings, populations, the
# browser and the data-parallel runs, which take minutes under the sanitizers), or those
# of a gtest filter. Any sanitizer report aborts the run with the report on stderr.
#   scripts/sanitize.sh                  # the fast subset
#   scripts/sanitize.sh 'Npy.*:Bvh.*'    # a gtest filter
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
SLOW='Shipped.*:Train.*Smoke*:Train.ResumeEqualsAnUninterruptedRun:Train.RolloutFineTuning*'
SLOW+=':Train.GoalConditioned*:Train.MixedTraining*:PopulateScene.*:Populate.TwoRanks*'
SLOW+=':View.HeadlessChromium*:DataParallel.*:Policy.DataParallel*'
filter=${1:-"*-$SLOW"}
if [ ! -f build-asan/build.ninja ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DGAMMA_SANITIZE=address,undefined
fi
cmake --build build-asan -j2 --target gamma_tests gamma
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
# print_stacktrace: UBSan names the line; LibTorch's own allocations that live until exit
# are not leaks of ours (LeakSanitizer then reports only what the tests leave behind).
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
start=$(date +%s)
build-asan/gamma_tests --gtest_filter="$filter" --gtest_brief=1
echo "sanitize: passed in $(( $(date +%s) - start )) s (filter $filter)"
