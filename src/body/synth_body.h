#pragma once
// A synthetic body in the official SMPL-X model-file schema, made by the project so
// that tests and the default demo need no licensed data. It is a union of closed,
// smoothly skinned tubes (torso-head, legs, feet, arms, palms, fingers, jaw, eyes) in
// SMPL-X model space: Y up, facing +Z, body-left at +X, T-pose, the SMPL-X 55-joint
// tree and joint order. Every joint is the centre of one vertex ring, so the joint
// regressor (ring means) is exact for every body shape. The ten shape components are
// linear edits a user recognises: stature, girth, leg length, shoulder width, hip
// width, arm length, torso length, chest depth, head size, limb muscularity.
// There are no pose correctives (posedirs are zero).
#include <cstdint>
#include <map>
#include <string>

#include "body/body_model.h"
#include "body/marker_set.h"
#include "core/npy.h"

namespace gm {

struct SynthBodyOptions {
  int target_vertices = 10000;  // [count] 500..200000; the result is within a few percent
                                // (small targets are limited by the jointed fingers)
  uint64_t seed = 0;            // 0: the canonical proportions; others jitter them by ~2%
};

// Names of the ten shape components, in beta order.
const std::vector<std::string>& synthShapeComponentNames();

struct SynthBody {
  std::map<std::string, NpyArray> arrays;  // the SMPLX_<GENDER>.npz members
  int64_t num_vertices = 0;
};

SynthBody makeSynthBody(Gender g, const SynthBodyOptions& opts);
// The SSM2-named 67-marker set at the same anatomical places on the synthetic mesh
// (identical topology for all genders, so one file serves all three).
MarkerSet synthMarkerSet(const SynthBodyOptions& opts);

// Writes SMPLX_{MALE,FEMALE,NEUTRAL}.npz and markers_ssm2_67.json into `dir`.
void writeSynthBody(const std::string& dir, const SynthBodyOptions& opts);

}  // namespace gm
