#pragma once
// A batched, differentiable SMPL-X-format body model on ATen, reading the official
// SMPLX_{MALE,FEMALE,NEUTRAL}.npz files (or our synthetic body in the same schema).
// The math is the reference smplx LBS: shape blend, joint regression, pose blend,
// rigid transform chain, linear blend skinning.
//
// Two paths:
//  * forward(): the full mesh (export, visualisation).
//  * prepare() + forwardSelected(): the marker-only path used in training and rollout.
//    Everything that depends only on betas (rest joints, shaped rest positions of the
//    selected vertices) is computed once per body; per frame only the joint chain and
//    the selected vertices are evaluated.
#include <ATen/core/Tensor.h>

#include <string>
#include <vector>

namespace gm {

enum class Gender { Neutral, Male, Female };
Gender parseGender(const std::string& s);  // "male", "female", "neutral" (case-insensitive)
const char* genderName(Gender g);
// SMPLX_MALE.npz etc.
std::string bodyModelFileName(Gender g);

struct BodyModelOptions {
  int num_betas = 10;           // shape components used (GAMMA: 10)
  int num_pca_comps = 12;       // hand PCA coefficients per hand (GAMMA: 12)
  bool flat_hand_mean = false;  // false: add the file's mean hand pose (smplx default)
  at::ScalarType dtype = at::kFloat;
};

// A body configuration for a batch of B. Undefined tensors mean zeros.
struct BodyPose {
  at::Tensor transl;         // [B,3] metres
  at::Tensor global_orient;  // [B,3] axis-angle
  at::Tensor body_pose;      // [B,63] 21 joints, axis-angle
  at::Tensor left_hand;      // [B,P] PCA coefficients
  at::Tensor right_hand;     // [B,P]
  at::Tensor jaw;            // [B,3]
  at::Tensor left_eye;       // [B,3]
  at::Tensor right_eye;      // [B,3]

  // GAMMA's 93 layout: transl 3 | global orient 3 | body pose 63 | lhand 12 | rhand 12.
  static BodyPose fromParams93(const at::Tensor& params);  // [B,93]
};

struct BodyShape {
  at::Tensor betas;       // [B,num_betas]
  at::Tensor expression;  // [B,E] or undefined
};

struct BodyOutput {
  at::Tensor vertices;  // [B,V,3] (full) or [B,K,3] (selected vertices)
  at::Tensor joints;    // [B,55,3] posed joints
};

// Shape-only quantities for a set of selected vertices, reused across frames.
struct ShapeCache {
  at::Tensor joints_rest;  // [S,55,3] shaped rest joints
  at::Tensor verts_rest;   // [S,K,3] shaped rest vertices at the selection
  at::Tensor posedirs;     // [486,K*3] pose correctives of the selection (undefined: all zero)
  at::Tensor weights;      // [K,55] skinning weights of the selection
  int64_t numBodies() const { return joints_rest.size(0); }
};

// The shape-independent part of prepare() for one vertex selection, for a caller that
// prepares many shapes on the same selection (the regressor's trainer, every step): the
// selected rows of the template, blend shapes, correctives and weights, and the joint
// regressor already applied to the template and to each blend shape (joints are linear in
// betas), so that a shape costs two small products instead of regressing the full mesh.
struct MarkerBasis {
  at::Tensor verts;           // [K,3] template at the selection
  at::Tensor shapedirs;       // [K,3,L]
  at::Tensor exprdirs;        // [K,3,E] or undefined (no expression space)
  at::Tensor joints;          // [55,3] J_regressor . template
  at::Tensor joint_dirs;      // [55,3,L] J_regressor . shapedirs
  at::Tensor joint_exprdirs;  // [55,3,E] or undefined
  at::Tensor posedirs;        // as ShapeCache::posedirs
  at::Tensor weights;         // as ShapeCache::weights
};

class BodyModel {
 public:
  // Loads an SMPL-X npz; missing keys or wrong shapes are IoError naming file and key.
  static BodyModel load(const std::string& npz_path, const BodyModelOptions& opts = {});

  int64_t numVertices() const { return v_template_.size(0); }
  int64_t numJoints() const { return static_cast<int64_t>(parents_.size()); }
  const std::vector<int64_t>& parents() const { return parents_; }
  const at::Tensor& faces() const { return faces_; }           // [F,3] int64
  const at::Tensor& vTemplate() const { return v_template_; }  // [V,3]
  const BodyModelOptions& options() const { return opts_; }
  const std::string& source() const { return source_; }
  int numExpression() const { return num_expr_; }

  // Full mesh. shape batch must be 1 or B (broadcast).
  BodyOutput forward(const BodyShape& shape, const BodyPose& pose) const;

  const at::Tensor& skinningWeights() const { return weights_; }  // [V,55]
  // Shaped rest vertices (every joint rotation identity, no pose correctives), [S,V,3].
  at::Tensor restVertices(const BodyShape& shape) const { return shapedVertices(shape, nullptr); }
  // Rest joints of the shaped body, [S,55,3] (no pose, no translation).
  at::Tensor restJoints(const BodyShape& shape) const;
  // Pelvis of the body at zero translation and orientation, [S,3]: the offset that
  // re-expressing parameters in a new frame needs.
  at::Tensor pelvisOffset(const BodyShape& shape) const;

  // Marker-only path. vertex_ids: the selected vertices (e.g. the 67 markers).
  ShapeCache prepare(const BodyShape& shape, const std::vector<int64_t>& vertex_ids) const;
  // The same from a basis built once (equal up to float rounding: the joints are summed
  // in another order).
  MarkerBasis markerBasis(const std::vector<int64_t>& vertex_ids) const;
  ShapeCache prepare(const BodyShape& shape, const MarkerBasis& basis) const;
  // Pose batch N must be a multiple of cache.numBodies(); poses are body-major
  // (pose i belongs to body i / (N / S)). Equals forward() at the selection.
  BodyOutput forwardSelected(const ShapeCache& cache, const BodyPose& pose) const;

  // Whether forwardSelected with gradients takes the fused loop path (for tests).
  bool fusedGradAppliesForTest(const ShapeCache& cache) const { return fusedGradApplies(cache); }

  // The 55 per-joint rotations as axis-angle [B,55,3] (hand PCA expanded, mean added).
  at::Tensor fullPose(const BodyPose& pose, int64_t batch) const;

 private:
  struct Chain {
    at::Tensor joints;  // [N,55,3] posed joints (without translation)
    at::Tensor A;       // [N,55,12] rest-relative transforms, rows of [R | t]
  };
  at::Tensor shapedVertices(const BodyShape& shape, const at::Tensor* ids) const;
  void checkShape(const BodyShape& shape) const;
  at::Tensor selection(const std::vector<int64_t>& vertex_ids) const;  // checked, as a tensor
  // The selected correctives (undefined when all zero) and skinning weights.
  void selectRows(const at::Tensor& idx, at::Tensor* posedirs, at::Tensor* weights) const;
  Chain rigidChain(const at::Tensor& rotmats, const at::Tensor& joints_rest) const;
  at::Tensor skin(const at::Tensor& A, const at::Tensor& weights, const at::Tensor& v_posed) const;
  int64_t inferBatch(const BodyPose& pose) const;
  // forwardSelected without gradients: plain loops per pose (body_model_loops.cpp).
  BodyOutput forwardSelectedLoops(const ShapeCache& cache, const BodyPose& pose) const;
  // forwardSelected with gradients for the pose only: one autograd node of loops
  // (body_model_grad.cpp); applies to float bodies whose cache needs no gradient.
  bool fusedGradApplies(const ShapeCache& cache) const;
  BodyOutput forwardSelectedFused(const ShapeCache& cache, const BodyPose& pose) const;

  BodyModelOptions opts_;
  std::string source_;
  at::Tensor v_template_;                 // [V,3]
  at::Tensor shapedirs_;                  // [V,3,num_betas]
  at::Tensor exprdirs_;                   // [V,3,E] or undefined
  at::Tensor posedirs_;                   // [486,V*3]
  at::Tensor j_regressor_;                // [55,V]
  at::Tensor weights_;                    // [V,55]
  at::Tensor faces_;                      // [F,3]
  at::Tensor hand_comp_l_, hand_comp_r_;  // [P,45]
  at::Tensor hand_mean_l_, hand_mean_r_;  // [45]
  std::vector<int64_t> parents_;
  at::Tensor parent_index_;  // [55] parents, root mapped to itself (built once at load)
  std::vector<at::Tensor> level_joints_, level_parents_;  // chain by tree depth
  int num_expr_ = 0;
};

}  // namespace gm
