#pragma once
// Start bodies for generation (paper 4.1): static poses from a held-out prepared
// dataset, or pose-prior samples with random shapes; placed on a grid on the floor.
#include <cstdint>

#include "core/config.h"
#include "infer/synthesizer.h"

namespace gm {

class InferenceModels;

// Bodies first..first+n-1 of a run: the same (seed, index) gives the same body whatever
// the batch size. Genders are those the models have regressors for.
StartBodies makeStartBodies(InferenceModels& models, const StartConfig& c, uint64_t seed,
                            int64_t first, int64_t n);

}  // namespace gm
