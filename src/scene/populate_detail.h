#pragma once
// Internal to the populate command (populate.cpp, populate_write.cpp): the steps of
// runPopulate, plan -> simulate -> write (measure and export).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "infer/synthesizer.h"
#include "models/gamma_policy.h"
#include "scene/navmesh.h"
#include "scene/scene_config.h"

namespace gm {

class BodyModel;
class InferenceModels;
class SceneSolids;
struct PopulatedBody;
class SceneMap;
struct SceneMesh;
struct PopulateResult;

namespace populate_detail {

struct Plan {
  Gender gender = Gender::Male;
  std::vector<float> betas, params;  // params: unplaced start pose (93)
  float start[3] = {0, 0, 0}, goal[3] = {0, 0, 0};
  NavPath path;
  double reference_length = 0;  // [m] the scene navmesh's shortest path (0: none complete)
  bool wide = false;            // path planned on the navmesh of avoid.plan_radius
  float facing = 0;
};

// DIMOS's navmesh measure (its evaluation/cal_metric_locomotion.py, check_inside): the share
// of the first `frames` frames of posed joints [T,55,3] (world, Z up) with any of the ankle
// and foot joints (SMPL-X 7, 10, 8, 11) not over the navmesh (1 mm tolerance; DIMOS tests
// each point strictly against the navmesh triangles). Populate's feet_outside judges the
// foot markers instead, which lie on the skin up to about 0.1 m farther out (heel, toe,
// outer ball) and are allowed 5 cm; both are reported.
double footJointsOffNavmesh(const NavMesh& nav, const at::Tensor& joints, int64_t frames);

// Every vertex of the posed body model, every frame of `s`, against the scene mesh's solids
// (independent of the search, which sees markers on a grid map): into pb's mesh_inside (share
// of frames with a vertex more than 2 cm inside), mesh_depth, mesh_deepest (where),
// mesh_deepest_s (when) and mesh_deepest_part (which part of the body: the vertex's strongest
// skinning joint, by SMPL-X's names).
void measureMeshPenetration(const BodyModel& bm, const SynthesizedSequence& s,
                            const SceneSolids& solids, PopulatedBody& pb);

// What the simulation of one body found besides its motion.
struct BodyRun {
  int64_t arrive_prim = -1;  // primitive that ended within goal_thresh of the path's end
  int64_t stood = 0;         // primitives stood before that (every candidate rejected)
  int64_t stood_scene = 0;   // of those, every candidate rejected by the scene itself
  int64_t waited = 0;        // primitives stood before that because the crowd's plan stood
  int64_t redraws = 0;       // the batch's re-draws (on its first body)
  // Crowd re-syncs (Crowd::sync) before arrival: count, corrections above kBigCorrection,
  // and the sum and largest of the corrections [m].
  int64_t syncs = 0, big_corrections = 0;
  double correction_sum = 0, correction_max = 0;
  static constexpr double kBigCorrection = 0.1;  // [m]
};

// Shape, start pose, start, goal and navmesh path of every body (seeded per body). A
// given start farther off the navmesh than the bake's agent radius gets no path (its
// note says how far off); a nearer one keeps its place (the crowd's agent starts at the
// navmesh's nearest point). With `wide` (the navmesh of avoid.plan_radius) a pair's path is
// planned on it where it joins start and goal (the pairs drawn stay the same).
std::vector<Plan> planBodies(const PopulateConfig& c, InferenceModels& models, const NavMesh& nav,
                             const SceneMap& map, const NavMesh* wide = nullptr);

// How the start pose of `p` (placed at its start, facing, on its floor) sits in the scene:
// `depth` [m] of the deepest marker (or limb capsule of avoid.limb_radius) in an obstacle, 0
// when clear; `clearance` [m] the markers' smallest obstacle distance (negative inside);
// `score`, at most 0 when the pose is acceptable: the deeper of the markers' (and capsules')
// and the vertices' depth beyond avoid.penetration_slack, and
// with avoid.start_clearance the shortfall of the clearance below it.
struct StartPoseFit {
  // depth [m] of the deepest marker (or limb capsule) inside an obstacle, clearance [m] of
  // the nearest marker to one, feet_off [m] of the farthest foot marker off the walkable area
  // (0 when every foot marker is on it), vertex_depth [m] of the deepest vertex of the posed
  // body model in an obstacle (0 when clear).
  float depth = 0, clearance = 0, feet_off = 0, vertex_depth = 0, score = 0;
};
StartPoseFit startPoseFit(const PopulateConfig& c, InferenceModels& models, const SceneMap& map,
                          const Plan& p);
// avoid.start_fit: while the start pose is not acceptable, up to that many fresh poses of the
// pose prior (start_pose_std) from `seed`; keeps the lowest score. Returns the kept pose's fit.
StartPoseFit fitStartPose(const PopulateConfig& c, InferenceModels& models, const SceneMap& map,
                          uint64_t seed, Plan& p);

// The navmesh of avoid.plan_radius, when it is wider than the scene's (and the waypoint
// follower leads); none when the scene leaves no floor for so wide an agent (every path is
// then planned on the scene's navmesh).
std::unique_ptr<NavMesh> planNavmesh(const PopulateConfig& c, const SceneMesh& scene);
// The navmesh of scene.measure_radius that the feet measures judge against; none when it
// is 0 or the scene's own radius (the scene's navmesh judges). A scene that yields no
// navmesh for it is an IoError naming the scene.
std::unique_ptr<NavMesh> measureNavmesh(const PopulateConfig& c, const SceneMesh& scene);

// What the simulation and the writing of a population read: its config, the models, the
// scene's navmesh and map, and every body's plan.
struct Population {
  const PopulateConfig& c;
  InferenceModels& models;
  const NavMesh& nav;
  const SceneMap& map;
  const std::vector<Plan>& plans;
};

// Where a population's latents come from: the policy (null: z ~ N(0, I)) and, when not
// null, a second one that draws `fast_share` of every node's children (config fast_policy).
struct Policies {
  GammaPolicy main{nullptr};
  GammaPolicy fast{nullptr};
};

// One batch of bodies `ids` walking to their goals with the latents of `policies`; fills
// seqs[id] and runs[id]; returns the wall time [s].
// progress(units): primitives done in this batch, all bodies.
double simulateBatch(const Population& w, const Policies& policies, const std::vector<int>& ids,
                     uint64_t batch_seed, std::vector<SynthesizedSequence>& seqs,
                     std::vector<BodyRun>& runs, const std::function<void(int64_t)>& progress);

// Measures every body against the scene and the others, and writes the outputs (npz,
// primitive HDF5, GLB, top-down PNG, summary JSON/CSV); fills res.
void writePopulation(const Population& w, const SceneMesh& scene,
                     std::vector<SynthesizedSequence>& seqs, const std::vector<BodyRun>& runs,
                     const std::string& yaml, PopulateResult& res);

}  // namespace populate_detail
}  // namespace gm
