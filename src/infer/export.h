#pragma once
// Writing synthesized sequences: AMASS-format SMPL-X npz (opens in numpy and the
// SMPL-X Blender add-on) and the primitive-level details in HDF5.
#include <string>

#include "data/motion.h"
#include "infer/synthesizer.h"

namespace gm {

class BodyModel;
struct MarkerSet;

// The stitched motion as an AMASS-style sequence at 40 fps; hands expanded from PCA to
// full axis-angle with the model's convention (mean added unless flat_hand_mean).
MotionSequence toMotionSequence(const SynthesizedSequence& s, const BodyModel& model,
                                const std::string& source);

// /primitives/{markers, blended, params, transf_rotmat, transf_transl, z, cost, t_his}
// and /motion/{params, markers}; attributes gender, betas, fps, marker names. Atomic.
void writeSequenceDetails(const std::string& path, const SynthesizedSequence& s,
                          const MarkerSet& markers, const std::string& config_yaml);

}  // namespace gm
