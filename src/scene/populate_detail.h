#pragma once
// Internal to the populate command (populate.cpp, populate_write.cpp): the steps of
// runPopulate, plan -> simulate -> write (measure and export).
#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "infer/synthesizer.h"
#include "models/gamma_policy.h"
#include "scene/navmesh.h"

namespace gm {

class InferenceModels;
class SceneMap;
struct SceneMesh;
struct PopulateResult;

namespace populate_detail {

struct Plan {
  Gender gender = Gender::Male;
  std::vector<float> betas, params;  // params: unplaced start pose (93)
  float start[3] = {0, 0, 0}, goal[3] = {0, 0, 0};
  NavPath path;
  float facing = 0;
};

// What the simulation of one body found besides its motion.
struct BodyRun {
  int64_t arrive_prim = -1;  // primitive that ended within goal_thresh of the path's end
  int64_t stood = 0;         // primitives stood before that (every candidate rejected)
  int64_t redraws = 0;       // the batch's re-draws (on its first body)
};

// Shape, start pose, start, goal and navmesh path of every body (seeded per body).
// With avoid.enabled, interior path corners are moved off the obstacles (SceneMap::pushAway).
std::vector<Plan> planBodies(const PopulateConfig& c, InferenceModels& models, const NavMesh& nav,
                             const SceneMap& map);

// One batch of bodies `ids` walking their paths; fills seqs[id] and runs[id]; returns
// the wall time [s]. progress(units): primitives done in this batch, all bodies.
double simulateBatch(const PopulateConfig& c, InferenceModels& models, GammaPolicy policy,
                     const NavMesh& nav, const SceneMap& map, const std::vector<Plan>& plans,
                     const std::vector<int>& ids, uint64_t batch_seed,
                     std::vector<SynthesizedSequence>& seqs, std::vector<BodyRun>& runs,
                     const std::function<void(int64_t)>& progress);

// Measures every body against the scene and the others, and writes the outputs (npz,
// primitive HDF5, GLB, top-down PNG, summary JSON/CSV); fills res.
void writePopulation(const PopulateConfig& c, InferenceModels& models, const SceneMesh& scene,
                     const NavMesh& nav, const SceneMap& map, const std::vector<Plan>& plans,
                     std::vector<SynthesizedSequence>& seqs, const std::vector<BodyRun>& runs,
                     const std::string& yaml, PopulateResult& res);

}  // namespace populate_detail
}  // namespace gm
