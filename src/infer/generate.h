#pragma once
// Random long-term generation (paper 4.1) and the `gamma generate` command: start bodies,
// recursive synthesis (optionally with search) in batches, and the per-sequence outputs.
#include <string>
#include <vector>

#include "core/config.h"
#include "infer/synthesizer.h"

namespace gm {

class InferenceModels;
class Progress;

// Primitives needed for `duration` seconds at 40 fps (first primitive 10 frames, each
// later one adds 10 - t_his).
int64_t primitivesFor(double duration, bool use_2frame);

struct SynthesisRun {
  std::vector<SynthesizedSequence> sequences;
  Synthesizer::Timing timing;
  double seconds = 0;       // wall time of synthesis (start bodies excluded)
  double body_seconds = 0;  // motion generated, summed over bodies
};

// n sequences of `duration` s from makeStartBodies(start), `batch` bodies at a time,
// latents N(0, I) seeded by (seed, batch index).
SynthesisRun synthesizeRandom(InferenceModels& models, const SynthesisConfig& syn,
                              const SearchConfig& search, const StartConfig& start, int64_t n,
                              double duration, int64_t batch, uint64_t seed, bool record_markers,
                              Progress* progress = nullptr);

struct GenerateResult {
  SynthesisRun run;
  std::vector<std::string> files;  // written outputs
  std::string summary_json;
};

GenerateResult runGenerate(const GenerateConfig& c, bool quiet = false);

}  // namespace gm
