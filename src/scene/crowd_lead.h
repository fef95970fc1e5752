#pragma once
// How the bodies of a populate batch follow the crowd (scene/crowd.h), primitive by
// primitive: the agents are moved to where the bodies really are (root motion), the crowd
// plans the primitive, and each body gets the point it heads for (the policy's goal and
// the search's goal term) and whether it waits standing because its plan waits.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/crowd.h"
#include "scene/scene_config.h"

namespace gm {

class NavMesh;
class SceneMap;

// What the crowd lead reads of a population's config (populate.cpp fills it).
struct CrowdLeadOptions {
  CrowdConfig crowd;
  bool avoid = true;            // the scene terms are on: stood bodies step away from walls
  double min_separation = 0.6;  // [m] kept between bodies: half of it is an agent's disc
  double goal_thresh = 0.5;     // [m] a body this near its goal does not wait for its plan
  double agent_radius = 0.25;   // [m] of the navmesh bake
  std::string scene;            // the scene's file, for errors
};

// The bodies of a batch where the crowd starts from: B bodies standing at `starts` [3B] (on
// the floor) with pelvis `pelvis` [3B] and start-pose markers `markers` [B,K,3] (world,
// row-major), heading for `goals` [3B] (the ends of their navmesh paths); `ids` name them
// in errors.
struct CrowdBodies {
  const std::vector<float>& starts;
  const std::vector<float>& pelvis;
  const float* markers;
  int64_t K;
  std::vector<float> goals;
  const std::vector<int>& ids;
};

class CrowdLead {
 public:
  // One agent per body of `bodies`. Throws naming the body when the navmesh has no
  // polygon near its start or goal.
  CrowdLead(const CrowdLeadOptions& o, const NavMesh& nav, const SceneMap& map, CrowdBodies bodies);

  // The crowd follows the bodies: every agent to its body's pelvis `cur` [3B], its
  // velocity from `prev` over `dt` seconds (the primitive just made). Corrections [m] per
  // body in `out` (-1 for bodies not re-synced: the first primitive).
  void sync(const std::vector<float>& cur, const std::vector<float>& prev, double dt,
            std::vector<float>& out);
  // Plans the next primitive (`dt` seconds) and writes each body's target [3B] into
  // `goal`; `arrived[k]`: body k stands at its goal; `stood[k]`: every candidate of body k
  // was rejected last primitive (it steps away from what held it). `wait[k]` is set when
  // body k's plan waits: the body stands this primitive. `track` [3B] (if given) gets
  // where each agent's plan is at the primitive's end.
  void plan(const std::vector<float>& cur, double dt, const bool* arrived,
            const std::vector<uint8_t>& stood, float* goal, std::vector<uint8_t>& wait,
            float* track = nullptr);
  void arrive(int k) { crowd_.arrive(k); }
  // Body k stands at its goal but steps aside for another this primitive.
  bool yielding(int k) const { return crowd_.yielding(k); }

 private:
  CrowdLeadOptions o_;
  const NavMesh& nav_;
  const SceneMap& map_;
  Crowd crowd_;
  std::vector<float> ends_;
  std::vector<int> stood_run_;  // primitives each body has stood (waits not counted)
};

}  // namespace gm
