#pragma once
// Random long-term generation (paper 4.1) and the `gamma generate` command: start bodies,
// recursive synthesis (optionally with search) in batches, and the per-sequence outputs.
#include <string>
#include <vector>

#include "infer/infer_config.h"
#include "infer/synthesizer.h"

namespace gm {

class InferenceModels;
class Progress;

// Primitives needed for `duration` seconds at 40 fps (first primitive 10 frames, each
// later one adds 10 - t_his).
int64_t primitivesFor(double duration, bool use_2frame);

struct SynthesisRun {
  std::vector<SynthesizedSequence> sequences;
  std::vector<int64_t> index;  // of each sequence among all n (data parallel: this rank's)
  Synthesizer::Timing timing;
  double seconds = 0;       // wall time of synthesis (start bodies excluded)
  double body_seconds = 0;  // motion generated, summed over bodies
};

// What synthesizeRandom makes: `sequences` of `duration` s from makeStartBodies(start),
// `batch` bodies at a time, latents N(0, I) seeded by (seed, batch index).
struct RandomSynthesis {
  const SynthesisConfig& synthesis;
  const SearchConfig& search;
  const StartConfig& start;
  int64_t sequences = 0;
  double duration = 0;  // [s]
  int64_t batch = 1;
  uint64_t seed = 0;
  bool record_markers = false;  // keep each primitive's markers in the sequences
  Progress* progress = nullptr;
};
// Data parallel: only this rank's batches (dist::forOwnedBatches; the same motion as one
// process makes).
SynthesisRun synthesizeRandom(InferenceModels& models, const RandomSynthesis& r);

struct GenerateResult {
  SynthesisRun run;                // this rank's sequences (all of them with one process)
  int64_t total_sequences = 0;     // over all ranks
  double total_body_seconds = 0;   // over all ranks
  double wall_seconds = 0;         // the slowest rank's synthesis time
  std::vector<std::string> files;  // written outputs
  std::string summary_json;
};

GenerateResult runGenerate(const GenerateConfig& c, bool quiet = false);

}  // namespace gm
