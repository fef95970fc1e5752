#pragma once
// Recursive motion synthesis with tree-based search (paper 3.3; official GenOP,
// gen_motion_long_in_Cubes[_parallel].py). Every level, each kept node draws
// `children` latents, the predictor decodes the next primitive's markers in the node's
// canonical frame, the regressor turns them into body parameters (first-frame jump
// smoothed), the body model reprojects them, and the next seed is the blend of
// predicted and reprojected markers. The best `keep` children per body survive by the
// search cost (children = keep = 1: plain generation). Batched over bodies, nodes and
// candidates; bodies of different genders share a batch.
#include <ATen/core/Tensor.h>

#include <functional>
#include <vector>

#include "body/body_model.h"
#include "core/canonical.h"
#include "core/layout.h"
#include "infer/infer_config.h"

namespace gm {

class InferenceModels;
class LatentSource;

// B start bodies, one static frame each, in world coordinates (Z up).
struct StartBodies {
  std::vector<Gender> genders;  // [B]
  at::Tensor betas;             // [B,num_betas]
  at::Tensor params;            // [B,93] GAMMA layout, or [B,2,93]: a moving start
};

// One level of the tree for the kept nodes, world frame; L = 10 frames.
struct PrimitiveLevel {
  int t_his = 1;               // seed frames at the start of this primitive
  at::Tensor markers;          // [M,L,K,3] seed + predicted markers (undefined if not recorded)
  at::Tensor blended;          // [M,L,K,3] seed + blended markers (undefined if not recorded)
  at::Tensor params;           // [M,L,93]
  at::Tensor joints;           // [M,L,3,3] pelvis, left hip, right hip (world)
  at::Tensor transf_R;         // [M,3,3] canonical -> world of this primitive
  at::Tensor transf_t;         // [M,3]
  at::Tensor z;                // [M,z_dim]
  at::Tensor cost;             // [M] search cost (zeros without search)
  at::Tensor candidates_cost;  // [B,m] cost of every candidate of each body (search only)
  at::Tensor parent;           // [M] int64, node of the previous level (-1 at level 0)
  at::Tensor held;             // [B] bool: bodies that stood still this level (commit)
};

// A finished sequence of one body: the best leaf traced back to the root.
struct SynthesizedSequence {
  Gender gender = Gender::Neutral;
  at::Tensor betas;        // [num_betas]
  at::Tensor params;       // [T,93] stitched: seed frames of later primitives dropped
  at::Tensor markers;      // [T,K,3] blended (the motion the search saw), if recorded
  std::vector<int> t_his;  // per primitive
  at::Tensor prim_markers, prim_blended, prim_params;  // [P,L,...] per primitive
  at::Tensor transf_R, transf_t, z, cost;              // [P,...]
};

struct SearchCostTerms {
  at::Tensor floor, skate, goal, facing, total;  // [N]
};

// Search cost of candidates (official searchop / parallel demo): markers [N,L,K,3]
// world (all markers, or only the foot markers when c.contact_markers is feet: then the
// skate term is the per-frame one of SearchConfig::contact_markers), floor [N] world height,
// pelvis_last [N,3], facing_last [N,3] (hip-frame y axis), goal [N,3] or undefined (no goal terms).
// fps for the marker speeds.
SearchCostTerms searchCost(const at::Tensor& markers, const at::Tensor& floor,
                           const at::Tensor& pelvis_last, const at::Tensor& facing_last,
                           const at::Tensor& goal, const SearchConfig& c, double fps);

// Param blending of the official code (dims 6.. only, axis-angle averages):
// frame t_his = mean(t_his-1, t_his+1), then frame t_his+1 = mean(t_his, t_his+2).
void blendFirstFrameJump(at::Tensor& params, int t_his);  // [N,L,93], in place

class Synthesizer {
 public:
  static constexpr double kFps = kDataFps;  // synthesis runs at the data's rate

  Synthesizer(InferenceModels& models, const SynthesisConfig& synthesis, const SearchConfig& search,
              bool record_markers = true);

  void start(const StartBodies& bodies);
  // One level. goal: [B,3] world (undefined: no goal); floor: [B] world floor height
  // under each body (undefined: 0). Every body moves: prepare, decode, the `keep` cheapest
  // per body, commit.
  const PrimitiveLevel& step(LatentSource& latents, const at::Tensor& goal = {},
                             const at::Tensor& floor = {});

  // The m candidates of every body for one level (body-major, N = B*m rows).
  struct Candidates {
    at::Tensor z, params, pred, blended, joints, cost;  // [N,...]; world markers and joints
    at::Tensor body;  // [N,L,K,3] the body model's markers in the world (for a cost hook)
    static constexpr at::Tensor Candidates::*kFields[] = {
        &Candidates::z,      &Candidates::params, &Candidates::pred, &Candidates::blended,
        &Candidates::joints, &Candidates::cost,   &Candidates::body};
  };
  // A level between its stages. Callers that judge candidates against a scene and make
  // bodies stand (scene/population_step.h) run the stages themselves; step() is the plain
  // sequence.
  // The inputs of candidate rows: canonical frame, seed, latents (drawn by decode), seed
  // parameters in the frame, goal (world and local) and floor.
  struct RowInputs {
    RigidTransform cf;
    at::Tensor x, z, seed_par_local, goal_c, goal_local, floor_c;
    RowInputs slice(int64_t from, int64_t len) const;
    RowInputs select(const at::Tensor& rows) const;
  };
  struct Level {
    RowInputs rows;        // of every candidate row (z undefined)
    at::Tensor floor;      // [B] as given to prepare()
    int64_t per_body = 0;  // m
    Candidates c;
    double search_seconds = 0;  // the caller's selection time, added to timing() by commit
  };
  // Extra cost [N'] of the candidates of `bodies` (m rows each) from their world markers
  // [N',L,K,3] (of the body model on the regressed parameters: what the output shows) and
  // joints [N',L,3,3] (pelvis, hips); +inf rejects a candidate.
  using CostHook = std::function<at::Tensor(const at::Tensor& markers, const at::Tensor& joints,
                                            const std::vector<int64_t>& bodies)>;
  // Edits the predicted markers [N,P,K,3] (world, float, contiguous: the new frames of
  // candidate rows) before the body regressor fits a body to them (scene/arm_push.h). It
  // runs on the decode's worker threads, so it may only read shared state.
  using PredictionHook = std::function<void(at::Tensor& markers)>;
  void setPredictionHook(PredictionHook hook) { predict_hook_ = std::move(hook); }
  Level prepare(const at::Tensor& goal, const at::Tensor& floor);
  // Every candidate row standing: the seed's last frame repeated (what a standing body
  // commits), zero cost.
  void stand(Level& lv) const;
  // Draws and decodes the candidates of `bodies` (null: all of them, replacing lv.c;
  // given: their rows of lv.c, which stand() or decode() filled before), scored by the
  // search cost plus `extra`.
  void decode(Level& lv, LatentSource& latents, const std::vector<int64_t>* bodies,
              const CostHook& extra = {});
  int64_t keepPerBody(const Level& lv) const;  // min(search.keep, m)
  // The keepPerBody() cheapest candidates of every body, [B*keep] flat row indices.
  at::Tensor cheapest(const Level& lv) const;
  // Commits the kept rows `sel` [B*keep] (body-major) as the next level; the bodies in
  // `standing` [B] bool (undefined: none) stand still: their new frames repeat their last
  // seed frame, so a rejected candidate is never committed.
  const PrimitiveLevel& commit(Level& lv, const at::Tensor& sel, const at::Tensor& standing = {});

  int64_t numBodies() const { return static_cast<int64_t>(genders_.size()); }
  int64_t depth() const { return static_cast<int64_t>(levels_.size()); }
  int64_t nodesPerBody() const { return nodes_per_body_; }
  // Last seed frame of every kept node, [B*nodesPerBody,3] world; node n is body n / npb.
  at::Tensor pelvis() const;
  // The current seed (world): markers [nodes,t,K,3], params [nodes,t,93].
  const at::Tensor& seedMarkers() const { return seed_markers_; }
  const at::Tensor& seedParams() const { return seed_params_; }
  // Markers of the body model on the last seed frame's parameters, [nodes,K,3] world
  // (what the output shows; the seed markers are the blend).
  at::Tensor seedBodyMarkers() const;
  const std::vector<PrimitiveLevel>& levels() const { return levels_; }

  // Traces the lowest-cost leaf of every body back to the root and stitches it.
  std::vector<SynthesizedSequence> finish() const;

  // Timing of the stages, accumulated over all steps [s].
  struct Timing {
    double predictor = 0, regressor = 0, body = 0, blend = 0, search = 0;
    Timing& operator+=(const Timing& o) {
      predictor += o.predictor, regressor += o.regressor, body += o.body, blend += o.blend;
      search += o.search;
      return *this;
    }
  };
  const Timing& timing() const { return timing_; }

 private:
  // Candidates of `bodies` (ascending body indices; null: all), m rows each, in that order,
  // from their rows of lv.rows.
  Candidates expand(LatentSource& latents, const Level& lv, const CostHook& extra,
                    const std::vector<int64_t>* bodies);
  // Everything of the candidates that is row by row (networks, body model, blending, the
  // search cost without the hooks) for the rows of `bodies`, in that order (the same number
  // each: all of a body's rows or an equal share of them); `body_markers`: also the body
  // model's markers in the world (Candidates::body, for the scene hooks); `per_body`: how
  // many rows each body has in all (the search cost is needed when more than it keeps).
  Candidates decodeRows(const std::vector<int64_t>& bodies, const RowInputs& in, bool body_markers,
                        int64_t per_body, Timing& timing) const;
  // The same, split into SynthesisConfig::workers shares run side by side: by body, or, with
  // fewer bodies than workers (the last ones walking while the others stand at their goals),
  // each body's nodes split over several workers.
  Candidates decodeSplit(const std::vector<int64_t>& bodies, const RowInputs& in,
                         bool body_markers);
  struct GenderGroup {
    Gender gender;
    std::vector<int64_t> bodies;  // body indices of this gender, ascending
    ShapeCache cache;             // prepared for those bodies
    at::Tensor betas;             // [S,nb]
    at::Tensor pelvis_offset;     // [S,3]
  };
  // FK of local params [N,L,93] of candidates grouped by body (m per body) ->
  // markers [N,L,K,3], joints [N,L,3,3] (pelvis, hips).
  // `bodies` as in expand (null: all).
  void forwardKinematics(const at::Tensor& params, int64_t m, at::Tensor& markers,
                         at::Tensor& joints, const std::vector<int64_t>* bodies = nullptr) const;
  at::Tensor regress(const at::Tensor& markers, int64_t m,
                     const std::vector<int64_t>* bodies = nullptr) const;  // [N,P,K*3] -> [N,P,93]
  // Rows (m per body) of group g's bodies among `bodies`, and their indices in the group.
  struct GroupRows {
    at::Tensor rows, local;  // local undefined: the whole group
  };
  GroupRows groupRows(const GenderGroup& g, int64_t m, const std::vector<int64_t>* bodies) const;
  at::Tensor nodeBodyIndex(int64_t per_body) const;  // [B*per_body]

  InferenceModels& models_;
  SynthesisConfig syn_;
  SearchConfig search_;
  bool record_markers_;
  std::vector<Gender> genders_;
  at::Tensor betas_, pelvis_offset_;  // [B,nb], [B,3]
  at::Tensor anchor_;                 // [B] lowest marker of the start frame (world z)
  at::Tensor start_floor_;            // [B] floor under the bodies at the first step
  std::vector<GenderGroup> groups_;
  std::vector<int64_t> marker_ids_;
  at::Tensor feet_idx_;  // [6] the foot markers (search.contact_markers: feet)
  int64_t nodes_per_body_ = 1;
  int t_his_ = 1;
  at::Tensor seed_markers_, seed_params_, seed_joints_;  // world
  std::vector<PrimitiveLevel> levels_;
  Timing timing_;
  PredictionHook predict_hook_;
};

// Places start bodies: pelvis at xy [B,2], facing the horizontal direction at angle
// `facing` [B] (radians from +x), lowest mesh vertex on the floor height [B]. params [B,93]
// in any frame, or [B,T,93] (the frames moved together, placed by the first); returns world
// params of the same shape.
at::Tensor placeBodies(InferenceModels& models, const std::vector<Gender>& genders,
                       const at::Tensor& betas, const at::Tensor& params, const at::Tensor& xy,
                       const at::Tensor& facing, const at::Tensor& floor);

}  // namespace gm
