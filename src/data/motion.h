#pragma once
// A body-motion sequence in memory (SMPL-X body part only, as GAMMA uses it), and the
// AMASS npz reader/writer. World frame: Z-up metres, as in AMASS.
#include <cstdint>
#include <string>
#include <vector>

#include "body/body_model.h"

namespace gm {

struct MotionSequence {
  std::string source;  // file it came from
  std::string subset;  // AMASS subset folder (CMU, KIT, ...) or "" if none
  Gender gender = Gender::Neutral;
  std::vector<float> betas;  // 10 shape coefficients
  double fps = 0;            // frames per second
  int64_t frames = 0;
  std::vector<float> transl;       // [frames*3]
  std::vector<float> root_orient;  // [frames*3] axis-angle, model -> world
  std::vector<float> pose_body;    // [frames*63] 21 body joints, axis-angle
  std::vector<float> pose_hand;    // [frames*90] left then right hand, full axis-angle
                                   // (optional: empty = zero hands)
};

// What `readAmass` found: the sequence, or why the file is not one.
enum class AmassStatus { Ok, NotAMotion, Invalid };
struct AmassRead {
  AmassStatus status = AmassStatus::Invalid;
  std::string message;  // for NotAMotion / Invalid: names the file, key and problem
  MotionSequence seq;
};

// Reads both published AMASS variants: SMPL+H "G" (poses T x 156, mocap_framerate) and
// SMPL-X "N"/stage-ii (poses T x 165 or 162, mocap_frame_rate, optional root_orient and
// pose_body, which are preferred when present). Per-subject shape.npz files (no poses)
// come back as NotAMotion. Never throws for bad content; Invalid names what is wrong.
AmassRead readAmass(const std::string& path);

// Writes an AMASS SMPL-X stage-ii style npz (poses T x 165 with zero jaw/eyes/hands,
// trans, betas (16, zero-padded), num_betas, gender, mocap_frame_rate,
// surface_model_type "smplx", root_orient, pose_body), which numpy and the SMPL-X
// Blender add-on open.
void writeAmassSmplx(const std::string& path, const MotionSequence& seq);

}  // namespace gm
