#pragma once
// Start bodies for generation (paper 4.1): static poses from a held-out prepared
// dataset, or pose-prior samples with random shapes; placed on a grid on the floor.
#include <cstdint>
#include <random>
#include <vector>

#include "infer/infer_config.h"
#include "infer/synthesizer.h"

namespace gm {

class InferenceModels;

// The genders a random body may have: male and female where the models have their
// regressors, else neutral.
std::vector<Gender> randomGenders(const InferenceModels& models);

// A random start body, not yet placed: betas ~ N(0, betas_std^2), then a pose-prior
// sample (latent ~ N(0, pose_std^2); 1 as the official code) with an upright root (SMPL-X's
// Y-up model in a Z-up world); params in the 93 layout. The same number of draws from `rng`
// whatever the spreads.
struct RandomBody {
  Gender gender = Gender::Neutral;
  std::vector<float> betas, params;
};
RandomBody sampleRandomBody(InferenceModels& models, Gender gender, double betas_std,
                            std::mt19937_64& rng, double pose_std = 1.0);

// Bodies first..first+n-1 of a run: the same (seed, index) gives the same body whatever
// the batch size. Genders are those the models have regressors for.
StartBodies makeStartBodies(InferenceModels& models, const StartConfig& c, uint64_t seed,
                            int64_t first, int64_t n);

}  // namespace gm
