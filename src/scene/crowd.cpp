#include "scene/crowd.h"

#include <DetourCommon.h>
#include <DetourCrowd.h>
#include <DetourNavMeshQuery.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "scene/crowd_plan.h"
#include "scene/navmesh.h"

namespace gm {

namespace {

// The Recast demo's avoidance presets (low, medium, good, high): dtCrowd::init's
// weights with velBias 0.5 and adaptive divisions / rings / depth.
dtObstacleAvoidanceParams avoidancePreset(int quality) {
  static const unsigned char kDivs[4] = {5, 5, 7, 7}, kRings[4] = {2, 2, 2, 3},
                             kDepth[4] = {1, 2, 3, 3};
  dtObstacleAvoidanceParams p;
  p.velBias = 0.5f;
  p.weightDesVel = 2.0f;
  p.weightCurVel = 0.75f;
  p.weightSide = 0.75f;
  p.weightToi = 2.5f;
  p.horizTime = 2.5f;
  p.gridSize = 33;
  p.adaptiveDivs = kDivs[quality];
  p.adaptiveRings = kRings[quality];
  p.adaptiveDepth = kDepth[quality];
  return p;
}

}  // namespace

struct Crowd::Impl {
  CrowdConfig c;
  dtCrowd* crowd = nullptr;
  const NavMesh* nav = nullptr;
  std::unique_ptr<SpaceTimePlanner> planner;
  struct Agent {
    int id = -1;  // the crowd's index
    float radius = 0;
    std::array<float, 3> goal{};  // world
    bool arrived = false;
    bool stuck = false;
  };
  std::vector<Agent> agents;
  double since_plan = 0;  // [s] since the last cooperative plan

  ~Impl() {
    if (crowd) dtFreeCrowd(crowd);
  }
  // The navmesh polygon nearest to p (Detour frame) within the crowd's placement box.
  dtPolyRef nearest(const float* p, float* on) const {
    dtPolyRef ref = 0;
    const dtNavMeshQuery* q = crowd->getNavMeshQuery();
    if (dtStatusFailed(
            q->findNearestPoly(p, crowd->getQueryHalfExtents(), crowd->getFilter(0), &ref, on)))
      return 0;
    return ref;
  }
  std::array<float, 3> position(int k) const {
    std::array<float, 3> w{};
    fromDetour(crowd->getAgent(agents[k].id)->npos, w.data());
    return w;
  }
  // Every agent's cooperative plan from where it is now.
  void replan() {
    std::vector<float> xy;
    std::vector<uint8_t> arrived, stuck;
    for (size_t k = 0; k < agents.size(); ++k) {
      const auto p = position(static_cast<int>(k));
      xy.insert(xy.end(), {p[0], p[1]});
      arrived.push_back(agents[k].arrived);
      stuck.push_back(agents[k].stuck);
    }
    planner->plan(xy, arrived, since_plan, stuck);
    since_plan = 0;
  }
};

float Crowd::Plan::speed() const {
  return std::hypot(vel[0], vel[1]);
}

Crowd::Crowd(const NavMesh& nav, const CrowdConfig& c, int max_agents, float max_radius)
    : impl_(std::make_unique<Impl>()) {
  impl_->c = c;
  impl_->crowd = dtAllocCrowd();
  GAMMA_CHECK(
      impl_->crowd && impl_->crowd->init(std::max(max_agents, 1), max_radius, nav.detour()),
      "crowd: DetourCrowd could not be initialised for " + std::to_string(max_agents) + " agents");
  const dtObstacleAvoidanceParams p = avoidancePreset(std::max(c.avoidance_quality, 0));
  impl_->crowd->setObstacleAvoidanceParams(0, &p);
  impl_->nav = &nav;
}

Crowd::~Crowd() = default;

int Crowd::size() const {
  return static_cast<int>(impl_->agents.size());
}

int Crowd::add(const float pos[3], const float goal[3], float radius, float height) {
  dtCrowdAgentParams ap;
  std::memset(&ap, 0, sizeof(ap));
  ap.radius = radius;
  ap.height = height;
  ap.maxAcceleration = static_cast<float>(impl_->c.max_acceleration);
  ap.maxSpeed = static_cast<float>(impl_->c.max_speed);
  // The Recast demo's ranges: neighbours within 12 radii, path shortcuts within 30.
  ap.collisionQueryRange = 12 * radius;
  ap.pathOptimizationRange = 30 * radius;
  ap.separationWeight = static_cast<float>(impl_->c.separation_weight);
  // The cooperative plan keeps the agents apart; DetourCrowd's own velocity-sampling
  // avoidance and separation react to neighbours only and add nothing measurable on top
  // of it (docs/inference.md): off unless asked for.
  ap.updateFlags = DT_CROWD_ANTICIPATE_TURNS | DT_CROWD_OPTIMIZE_VIS | DT_CROWD_OPTIMIZE_TOPO;
  if (impl_->c.avoidance_quality >= 0) ap.updateFlags |= DT_CROWD_OBSTACLE_AVOIDANCE;
  if (impl_->c.separation_weight > 0) ap.updateFlags |= DT_CROWD_SEPARATION;
  ap.obstacleAvoidanceType = 0;
  ap.queryFilterType = 0;
  float p[3], g[3], on[3], gon[3];
  toDetour(pos, p);
  toDetour(goal, g);
  const dtPolyRef ref = impl_->nearest(p, on), gref = impl_->nearest(g, gon);
  if (!ref || !gref || std::hypot(on[0] - p[0], on[2] - p[2]) > 2 * radius) return -1;
  const int id = impl_->crowd->addAgent(on, &ap);
  if (id < 0) return -1;
  Impl::Agent a;
  a.id = id;
  a.radius = radius;
  a.goal = {goal[0], goal[1], goal[2]};
  impl_->agents.push_back(a);
  return size() - 1;
}

void Crowd::arrive(int k) {
  Impl::Agent& a = impl_->agents.at(k);
  a.arrived = true;
  impl_->crowd->resetMoveTarget(a.id);
}

void Crowd::setStuck(int k, bool stuck) {
  impl_->agents.at(k).stuck = stuck;
}

void Crowd::advance(double seconds) {
  Impl& m = *impl_;
  if (!m.planner) {
    SpaceTimePlanner::Options o;
    o.cell = m.c.plan_cell;
    o.speed = m.c.max_speed;
    o.window = m.c.plan_window;
    o.edge = m.c.plan_edge;
    o.give_way = m.c.give_way;
    o.margin = m.c.radius_margin;
    o.grow = m.c.margin_grow;
    o.trail = m.c.plan_trail;
    m.planner = std::make_unique<SpaceTimePlanner>(*m.nav, o);
    for (const auto& a : m.agents) m.planner->add(a.goal[0], a.goal[1], a.radius);
  }
  m.replan();
  // Each agent walks its plan: the velocity that takes it to the plan's point at the end
  // of every sub-step (DetourCrowd keeps it on the navmesh, limits its acceleration and
  // resolves overlaps).
  const int n = std::max(1, static_cast<int>(std::lround(seconds / m.c.substep)));
  const double h = seconds / n;
  for (int i = 0; i < n; ++i) {
    for (size_t k = 0; k < m.agents.size(); ++k) {
      const Impl::Agent& a = m.agents[k];
      if (a.arrived && !m.planner->yielding(static_cast<int>(k))) continue;
      const auto p = m.position(static_cast<int>(k));
      const auto q = m.planner->at(static_cast<int>(k), m.since_plan + h);
      float v[3] = {static_cast<float>((q[0] - p[0]) / h), static_cast<float>((q[1] - p[1]) / h),
                    0};
      const float s = std::hypot(v[0], v[1]), top = static_cast<float>(m.c.max_speed);
      if (s > top) v[0] *= top / s, v[1] *= top / s;
      float r[3];
      toDetour(v, r);
      m.crowd->requestMoveVelocity(a.id, r);
    }
    m.crowd->update(static_cast<float>(h), nullptr);
    m.since_plan += h;
  }
}

std::array<float, 3> Crowd::ahead(int k, double seconds) const {
  const auto q = impl_->planner->at(k, impl_->since_plan + seconds);
  const auto p = impl_->position(k);
  return {q[0], q[1], p[2]};
}

bool Crowd::yielding(int k) const {
  return impl_->planner && impl_->planner->yielding(k);
}

double Crowd::plannedSpeed(int k) const {
  if (!impl_->planner || impl_->since_plan <= 0) return 0;
  const auto a = impl_->planner->at(k, 0), b = impl_->planner->at(k, impl_->since_plan);
  return std::hypot(b[0] - a[0], b[1] - a[1]) / impl_->since_plan;
}

Crowd::Plan Crowd::plan(int k) const {
  const dtCrowdAgent* a = impl_->crowd->getAgent(impl_->agents.at(k).id);
  Plan p;
  fromDetour(a->npos, p.pos.data());
  fromDetour(a->vel, p.vel.data());
  return p;
}

float Crowd::sync(int k, const float pos[3], const float vel[3]) {
  dtCrowdAgent* a = impl_->crowd->getEditableAgent(impl_->agents.at(k).id);
  float p[3], v[3], before[3];
  toDetour(pos, p);
  toDetour(vel, v);
  dtVcopy(before, a->npos);
  // The crowd's own query; movePosition changes only its node pool, not the navmesh.
  auto* q = const_cast<dtNavMeshQuery*>(impl_->crowd->getNavMeshQuery());
  if (a->corridor.getPathCount() > 0 && a->corridor.movePosition(p, q, impl_->crowd->getFilter(0)))
    dtVcopy(a->npos, a->corridor.getPos());
  v[1] = 0;
  dtVcopy(a->vel, v);
  dtVcopy(a->dvel, v);
  dtVcopy(a->nvel, v);
  // The body may stand where the eroded navmesh does not reach (closer to a wall than the
  // bake's agent radius): the agent stays on the navmesh's nearest point.
  return std::hypot(a->npos[0] - before[0], a->npos[2] - before[2]);
}

}  // namespace gm
