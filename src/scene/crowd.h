#pragma once
// The crowd that leads a population (not in the paper, which walks one body in an empty
// world): every body is an agent of Recast's DetourCrowd on the scene's navmesh. Each
// primitive the crowd plans all agents together: a cooperative space-time plan of every
// agent from where it is (scene/crowd_plan.h: nobody plans into another's disc, one waits
// at a door while another comes through), which each DetourCrowd agent then walks over
// the primitive's duration (kept on the navmesh, acceleration-limited, overlaps resolved).
// The policy and the search follow each agent's plan (ahead()), and once the primitive is
// chosen the agent is moved to where the body really is (sync): the animation drives the
// agent, the root-motion pattern of game engines
// (../shared/reference/crowd-and-animation.md). World frame Z up; Detour's Y-up frame
// stays inside crowd.cpp and navmesh.cpp.
#include <array>
#include <memory>

#include "scene/scene_config.h"

namespace gm {

class NavMesh;

class Crowd {
 public:
  // Room for `max_agents` agents of radius at most `max_radius` [m].
  Crowd(const NavMesh& nav, const CrowdConfig& c, int max_agents, float max_radius);
  ~Crowd();
  Crowd(const Crowd&) = delete;
  Crowd& operator=(const Crowd&) = delete;

  // Adds an agent of `radius` and `height` [m] at the navmesh point nearest to `pos`
  // (world), heading for `goal`; its index, or -1 when no navmesh polygon lies within
  // 2 radii of `pos` (horizontally) or the goal has none within that.
  int add(const float pos[3], const float goal[3], float radius, float height);
  // Agent k is at its goal: it stays there, and the others' plans go round its disc.
  void arrive(int k);
  // Agent k's body has stood a while whatever its plan said (CrowdConfig::stuck_after):
  // the others' plans go round where it stands (SpaceTimePlanner::plan).
  void setStuck(int k, bool stuck);
  // Advances every agent by `seconds` in sub-steps of CrowdConfig::substep.
  void advance(double seconds);

  // Where agent k is after advance(), and its velocity (world).
  struct Plan {
    std::array<float, 3> pos{}, vel{};
    float speed() const;  // horizontal [m/s]
  };
  Plan plan(int k) const;

  // Moves agent k to where its body is (pelvis `pos`, velocity `vel`, world), keeping its
  // corridor valid (dtPathCorridor::movePosition); returns the horizontal distance [m]
  // from the agent's planned position to where it now is (how far the body did not
  // follow the plan).
  float sync(int k, const float pos[3], const float vel[3]);

  int size() const;
  // Agent k's cooperative plan `seconds` after the end of the last advance() (world; the
  // height is the agent's now).
  std::array<float, 3> ahead(int k, double seconds) const;
  // How fast agent k's plan moved over the last advance() [m/s] (0: it waits).
  double plannedSpeed(int k) const;
  // Agent k stands at its goal but gives way to another this plan (CrowdConfig::give_way):
  // it walks its plan like the others.
  bool yielding(int k) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gm
