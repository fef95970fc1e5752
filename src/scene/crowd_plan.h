#pragma once
// Cooperative space-time planning for the crowd (windowed cooperative A*, Silver 2005,
// "Cooperative Pathfinding"): on a grid over the navmesh, agents are planned one after the
// other through (cell, time); each planned path is reserved, so that a later agent's path
// keeps its disc clear of every earlier agent's disc at every time step, waiting where it
// must. The window is short (a few seconds) and everything is planned again from where
// the agents really are, so that the order matters little and nobody is planned into a
// corner for long; beyond the window a static distance to the goal guides each agent.
// This is what gets bodies through doors and corridors crossed both ways: two agents
// never plan to meet face to face in a door, one waits (DetourCrowd's local avoidance
// alone reacts only when they already meet, and jams there).
#include <array>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace gm {

class NavMesh;

class SpaceTimePlanner {
 public:
  struct Options {
    double cell = 0.2;    // [m] grid cell
    double speed = 1.2;   // [m/s] a straight step of one cell per time step
    double window = 6.0;  // [s] planned ahead
    // A step into a cell nearer than `edge` [m] to the grid's edge (the navmesh's
    // boundary: walls at the bake's agent radius beyond it) costs up to half a time step
    // more, linearly in how near: plans keep off walls and round corners with room where
    // the way is wide (a walking body's farthest finger is 0.41 m from its pelvis in the
    // median frame, docs/inference.md), and squeeze
    // through where it is not (0: off).
    double edge = 0;
    // Agents at their goals give way: one standing within kYieldRange of an agent held
    // back kPatience plans is planned again, after every other agent, for at least
    // kYieldPlans plans and until it is back on its goal cell, so that it steps aside
    // and returns (off: agents at their goals never move, and one standing in a door
    // or a corridor closes it for good).
    bool give_way = false;
    // The discs' margin grows with the plan's time: each disc is `margin` [m] less than its
    // radius now and grows linearly to its radius `grow` [s] into the plan. Where the bodies
    // are now is known (they keep the separation, 2 (radius - margin) apart), where they
    // will be is not (a body follows its plan to within several centimetres): two agents
    // standing closer than their discs are not boxed in, and their plans part over the
    // first `grow` seconds (0: the full discs from the first step).
    double margin = 0;
    double grow = 0;
    // Each planned agent's reservation at time t covers its plan from `trail` * t to t: a
    // body that walks slower than its plan (the populations' bodies walk 0.6-0.7 of it) is
    // still inside a disc the others keep clear of, and a follower's plan keeps behind
    // where its leader will really be (1: the plan's position only).
    double trail = 1;
  };
  SpaceTimePlanner(const NavMesh& nav, const Options& o);

  // An agent of disc `radius` [m] heading for (gx, gy) (world); its index.
  int add(float gx, float gy, float radius);
  // Plans every agent from its position pos[2k..2k+1] (world xy), `elapsed` seconds after
  // the last plan; agents with arrived[k] stay where they are and are planned first, then
  // the others (see plan() for the order). Agents with stuck[k] (empty: none), whose
  // bodies have stood for a while whatever their plans said, are planned last, and the
  // others plan round where they stand instead of waiting for plans they do not walk.
  void plan(const std::vector<float>& pos, const std::vector<uint8_t>& arrived, double elapsed = 0,
            const std::vector<uint8_t>& stuck = {});
  // Agent k's planned position t seconds after the last plan (world xy, interpolated
  // between time steps; the end of the plan after its last step).
  std::array<float, 2> at(int k, double t) const;
  // Whether agent k's last plan reaches its goal cell within the window.
  bool reaches(int k) const { return agents_[k].reaches; }
  // Whether agent k, at its goal, gives way to another this plan (Options::give_way).
  bool yielding(int k) const { return agents_[k].yield > 0; }
  double stepSeconds() const { return dt_; }
  // Grid cells on the navmesh (for tests and reports).
  int64_t walkableCells() const;

 private:
  struct Agent {
    int goal = -1;  // cell
    float radius = 0;
    std::vector<float> dist;        // [cells] steps to the goal on the static grid (-1 unreachable)
    std::vector<int32_t> path;      // cell per time step from the last plan
    std::vector<int32_t> previous;  // the plan before
    bool reaches = false;
    int best_dist = 1 << 30;  // fewest steps to the goal seen so far
    int stalled = 0;          // plans since that improved
    int yield = 0;            // plans it still gives way (at its goal)
    int away = 0;             // plans it has given way since it last stood
  };
  void edgeCosts(double edge);
  int cellOf(float x, float y) const;  // nearest walkable cell, -1 when none near
  std::array<float, 2> centre(int c) const;
  void mark(int c, int t, float radius, int delta);  // reservation counts around c at step t
  const std::vector<std::array<int, 2>>& discOffsets(float r);  // cells of a disc, cached
  void reserve(int k);        // agent k's planned path, with its trail (Options::trail)
  float shrink(int t) const;  // [m] the discs' sum less than their radii at step t (Options::grow)
  void planOne(int k, int start, bool stay, bool yielding = false);
  // Which agents at their goals give way this plan; returns those that stay.
  std::vector<uint8_t> giveWay(const std::vector<int>& start, const std::vector<uint8_t>& arrived);
  float offPrevious(const Agent& a, int t, int e) const;  // cost of leaving the last plan
  // Agent a's steps to its goal on the grid without the `blocked` cells (empty: none).
  void distances(Agent& a, const std::vector<uint8_t>& blocked) const;
  void parkedChanged(const std::vector<int>& start, const std::vector<uint8_t>& arrived);

  double cell_, dt_;
  int steps_;  // time steps in the window
  double ox_ = 0, oy_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<uint8_t> walk_;
  std::vector<float> edge_cost_;  // [cells] extra cost of a step into each cell
  std::vector<Agent> agents_;
  bool give_way_ = false;
  double margin_ = 0, grow_ = 0, trail_ = 1;
  float rmax_ = 0;
  int shift_ = 0;                // time steps from the last plan to this one
  std::vector<uint8_t> parked_;  // who stays put (arrived, not giving way) in the distance fields
  // [(steps+1) * cells] discs that block a cell (16 bits: an agent's trail puts several of
  // its discs on a cell, Options::trail)
  std::vector<uint16_t> reserved_;
  std::unordered_map<uint32_t, std::vector<std::array<int, 2>>> discs_;  // by radius (bits)
  // A* scratch [(steps+1) * cells]: cost so far and the state it came from, valid where
  // `search` is this search's number (no clearing of the 5 MB per search).
  struct State {
    float best;
    int32_t parent;
    uint32_t search;
  };
  std::vector<State> states_;
  uint32_t search_ = 0;
  std::vector<std::pair<float, int>> open_;  // the open list's buffer
};

}  // namespace gm
